# python/tumbler_io.py (the run-file reader) on a synthetic run file. Debian's h5py and numpy are
# installed for /usr/bin/python3 (scripts/setup.sh), not for a pyenv python3 on PATH.
add_test(NAME python_tumbler_io COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_tumbler_io.py)
set_tests_properties(python_tumbler_io PROPERTIES LABELS fast TIMEOUT 60)
