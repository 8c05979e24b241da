# The control library's tests: every tests/control/test_*.cpp is one
# GoogleTest executable linked to srw_control.
srw_add_test_folder(control srw_control)
