# The collision library's tests: every test_*.cpp here is one executable.
srw_add_test_folder(collision srw_collision)
