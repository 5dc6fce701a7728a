# Unit tests of common/ (in-process, no DDS): tests/common mirrors common/.
unit_tests = {
  'math' : hx_kin_dep,
  'arm' : hx_kin_dep,
  'quad' : hx_kin_dep,
  'rotor' : hx_model_dep,
  'dyn' : hx_model_dep,
  'integ' : hx_model_dep,
  'pid' : hx_ctl_dep,
  'traj' : hx_ctl_dep,
  'metrics' : hx_ctl_dep,
  'scenario' : hx_scen_dep,
  'msg' : hx_sim_dep,
  'plantsim' : hx_sim_dep,
  'armsim' : hx_sim_dep,
  'ctlsim' : hx_sim_dep,
  'records' : hx_sim_dep,
  'cosim' : hx_sim_dep,
  'validate' : hx_sim_dep,
  'alloc' : hx_ctl2_dep,
  'cascade' : hx_ctl2_dep,
  'openloop' : hx_ctl2_dep,
  'pendulum' : hx_ident_dep,
  'fit' : hx_ident_dep,
  'tune' : hx_tune_dep,
  'compare' : hx_cmp_dep,
}
foreach name, dep : unit_tests
  exe = executable('test_' + name, 'common' / 'test_' + name + '.c', dependencies : dep)
  test(name, exe, suite : 'unit', timeout : 300,
    workdir : meson.project_source_root())
endforeach

service_targets = []
foreach _, exe : service_exes
  service_targets += exe
endforeach

subdir('cli')
subdir('integration')
subdir('crash')
subdir('multihost')
subdir('security')
subdir('container')

# Benchmarks that print figures (tests/bench/); built, never run as tests.
executable('bench-validate', 'bench' / 'validate.c', dependencies : hx_sim_dep)
