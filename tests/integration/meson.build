# Integration tests: the real services as separate processes over real Cyclone
# DDS on the loopback-only configuration. They run one at a time, since each
# run already keeps both cores busy.
integration_tests = ['run-default', 'determinism', 'kill-controller', 'missing-participant',
                     'concurrent-runs']
foreach name : integration_tests
  test(name, find_program(name + '.sh'), suite : 'integration', is_parallel : false,
    timeout : 300, env : ['HEXSIM=' + hexsim.full_path()],
    depends : [hexsim] + service_targets)
endforeach

# The in-process runner (common/hx_cosim) against the distributed services, byte for byte.
hexsim_inprocess = executable('hexsim-inprocess', 'hexsim_inprocess.c', dependencies : hxcommon_dep)
test('inprocess-identical', find_program('inprocess-identical.sh'), suite : 'integration',
  is_parallel : false, timeout : 300,
  env : ['HEXSIM=' + hexsim.full_path(), 'HEXSIM_INPROCESS=' + hexsim_inprocess.full_path()],
  depends : [hexsim, hexsim_inprocess] + service_targets)
