# The hexsim command line: one file per subcommand over common/ (and, for `run`,
# the services' DDS layer, to follow the run's status).
hexsim = executable('hexsim', 'hexsim.c', 'cli_common.c', 'cli_massprops.c', 'cli_run.c',
  'cli_proc.c',
  'cli_report.c', 'cli_pendulum.c', 'cli_fit.c', 'cli_yaml.c', 'cli_tune.c',
  'cli_security.c',
  c_args : ['-DHEXSIM_VERSION="' + meson.project_version() + '"'],
  dependencies : [hxcommon_dep, svc_dep], install : true)
