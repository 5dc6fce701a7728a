# The hexsim command line: one file per subcommand over common/ (and, for `run`,
# the services' DDS layer, to follow the run's status). The executable itself is
# made by the top-level meson.build, so that it lands at build/hexsim.
hexsim_sources = files('hexsim.c', 'cli_common.c', 'cli_massprops.c', 'cli_run.c', 'cli_proc.c',
  'cli_report.c', 'cli_pendulum.c', 'cli_fit.c', 'cli_yaml.c', 'cli_tune.c', 'cli_security.c',
  'cli_compare.c', 'cli_prov.c', 'cli_table.c', 'cli_export.c', 'cli_echo.c', 'cli_sweep.c',
  'cli_sweep_map.c')
hexsim_c_args = []
