# Tests of the hexsim command line (no DDS traffic: massprops and --help).
test('cli-massprops', find_program('massprops.sh'), suite : 'cli', timeout : 120,
  env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim] + service_targets)
