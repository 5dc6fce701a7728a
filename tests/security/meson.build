# DDS Security at run time: `hexsim security init` sets, the real services with --secure over
# real Cyclone DDS on loopback, and participants from outside the set (sec_peer) that try to
# join. One at a time, like the integration tests.
sec_peer = executable('sec_peer', 'sec_peer.c', dependencies : hexsim_idl_dep)
security_tests = ['secure-identical', 'secure-errors', 'secure-intruder', 'secure-logger-perms',
  'secure-forger']
foreach name : security_tests
  test(name, find_program(name + '.sh'), suite : 'security', is_parallel : false, timeout : 300,
    env : ['HEXSIM=' + hexsim.full_path(), 'SEC_PEER=' + sec_peer.full_path()],
    depends : [hexsim, sec_peer] + service_targets)
endforeach
