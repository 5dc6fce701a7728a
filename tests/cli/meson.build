# Tests of the hexsim command line (no DDS traffic: massprops and --help).
test('cli-massprops', find_program('massprops.sh'), suite : 'cli', timeout : 120,
  env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim] + service_targets)
test('cli-pendulum', find_program('pendulum.sh'), suite : 'cli', timeout : 60,
  env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim])
test('cli-fit-geometry', find_program('fit.sh'), suite : 'cli', timeout : 180,
  env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim])
# The scenario loader's limits: alias bombs, huge files, devices and FIFOs refused at once.
test('cli-limits', find_program('limits.sh'), suite : 'cli', timeout : 180,
  env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim])
test('cli-tune', find_program('tune.sh'), suite : 'cli', timeout : 180,
  env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim])
# `hexsim report` after a short real run over DDS (loopback-only configuration).
test('cli-report', find_program('report.sh'), suite : 'cli', timeout : 180, is_parallel : false,
  env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim] + service_targets)
# `hexsim security init`: the generated DDS Security set (openssl; skipped without it), and
# Cyclone's security plugins enforcing it (security_probe, loopback only).
security_probe = executable('security_probe', 'security_probe.c', dependencies : hexsim_idl_dep)
test('cli-security', find_program('security.sh'), suite : 'cli', timeout : 60,
  env : ['HEXSIM=' + hexsim.full_path(), 'SECURITY_PROBE=' + security_probe.full_path()],
  depends : [hexsim, security_probe])
# The exit-status table of every subcommand; usage errors refused before anything starts.
test('cli-exit-status', find_program('exit-status.sh'), suite : 'cli', timeout : 120,
  env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim] + service_targets)
# `hexsim sweep`: the grid in process on two cores, rows equal to lone runs, resume, refused points.
test('cli-sweep', find_program('sweep.sh'), suite : ['cli', 'sweep'], timeout : 180,
  env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim])
# `hexsim sweep --slurm`: a one-node Slurm cluster started and stopped by the test (root; skipped
# without the packages), the job array collected equal to the local sweep, a failed task resubmitted.
test('cli-sweep-slurm', find_program('sweep-slurm.sh'), suite : ['cli', 'sweep'], timeout : 300,
  is_parallel : false, env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim])
