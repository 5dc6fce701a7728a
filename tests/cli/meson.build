# Tests of the hexsim command line.
