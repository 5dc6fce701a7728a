# The hexsim command line: one file per subcommand over common/.
hexsim = executable('hexsim', 'hexsim.c', 'cli_common.c', 'cli_massprops.c',
  c_args : ['-DHEXSIM_VERSION="' + meson.project_version() + '"'],
  dependencies : hxcommon_dep, install : true)
