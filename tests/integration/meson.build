# Integration tests: the real services as separate processes over real Cyclone
# DDS on the loopback-only configuration. They run one at a time, since each
# run already keeps both cores busy.
integration_tests = ['run-default', 'determinism', 'kill-controller', 'missing-participant',
                     'concurrent-runs', 'domain-auto', 'pin', 'controller-template',
                     'controller-cmd', 'controller-cascade', 'compare-controllers', 'same-run-id']
foreach name : integration_tests
  test(name, find_program(name + '.sh'), suite : 'integration', is_parallel : false,
    timeout : name == 'compare-controllers' ? 900 : 300, env : ['HEXSIM=' + hexsim.full_path()],
    depends : [hexsim] + service_targets)
endforeach

# `hexsim run --inprocess` (common/cosim/hx_cosim) against the distributed services, byte for byte.
test('inprocess-identical', find_program('inprocess-identical.sh'), suite : 'integration',
  is_parallel : false, timeout : 300, env : ['HEXSIM=' + hexsim.full_path()],
  depends : [hexsim] + service_targets)

# A stranger writing ActuatorCommands into a run (security off): validation and source pinning.
rogue = executable('rogue', 'rogue.c', dependencies : svc_dep)
test('rogue-publisher', find_program('rogue-publisher.sh'), suite : 'integration',
  is_parallel : false, timeout : 300,
  env : ['HEXSIM=' + hexsim.full_path(), 'ROGUE=' + rogue.full_path()],
  depends : [hexsim, rogue] + service_targets)
# A passive extra reader of every run's stream topics (startup-stall.sh, tests/bench/startup).
lurker = executable('lurker', 'lurker.c', dependencies : svc_dep)
# A controller on another DDS implementation (services/fastdds), with the lurker in its runs:
# skips when it is not built.
test('controller-fastdds', find_program('controller-fastdds.sh'), suite : 'integration',
  is_parallel : false, timeout : 300,
  env : ['HEXSIM=' + hexsim.full_path(), 'FASTDDS_CONTROLLER=' + fastdds_controller_path,
         'LURKER=' + lurker.full_path()],
  depends : [hexsim, lurker] + service_targets + fastdds_targets)
# A service stopped longer than the DDS lease before it is ready is waited for, not taken for dead.
test('startup-pause', find_program('startup-pause.sh'), suite : 'integration',
  is_parallel : false, timeout : 300,
  env : ['HEXSIM=' + hexsim.full_path(), 'FASTDDS_CONTROLLER=' + fastdds_controller_path],
  depends : [hexsim] + service_targets + fastdds_targets)
test('startup-stall', find_program('startup-stall.sh'), suite : 'integration',
  is_parallel : false, timeout : 300,
  env : ['HEXSIM=' + hexsim.full_path(), 'LURKER=' + lurker.full_path()],
  depends : [hexsim, lurker] + service_targets)
