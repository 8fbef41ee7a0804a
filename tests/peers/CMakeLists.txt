# Tests of this part: cbostm_add_test(NAME files...)
