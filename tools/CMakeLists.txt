add_subdirectory(cboscan)
