# The plant against an independent multibody engine: MuJoCo (Debian's libmujoco-dev), built
# only where the library is found (scripts/install-deps installs it, so CI runs these).
mujoco_dep = cc.find_library('mujoco', has_headers : ['mujoco/mujoco.h'], required : false)
if mujoco_dep.found()
  oracle_exe = executable('oracle_mujoco', 'oracle_mujoco.c',
    dependencies : [hx_sim_dep, mujoco_dep], c_args : ['-D_DEFAULT_SOURCE'])
  foreach scen : ['hover-arm', 'arm-hard']
    test('oracle-' + scen, oracle_exe, args : ['scenarios' / scen + '.yaml'], suite : 'oracle',
      timeout : 300, workdir : meson.project_source_root())
  endforeach
endif
