# Sources of this part are added to the cbostm library target.
target_sources(cbostm PRIVATE
)
