hexsim = executable('hexsim', 'hexsim.c', 'cli_massprops.c',
  dependencies : hxcommon_dep, install : true)
