# Multi-host tests: three hosts as network namespaces joined by veth pairs to a
# bridge, addressed only in 198.18.0.0/15, one Cyclone configuration per host
# (tests/multihost/lib.sh). They need root and iproute2 and skip (77) without;
# the netem one uses the userspace link impairer (impair.c, a test helper, not
# installed) where the kernel has no sch_netem. One at a time.
impair = executable('impair', 'impair.c', install : false)

multihost_tests = {
  'distributed' : ['distributed.sh', []],
  'secure' : ['secure.sh', []],
  'netem' : ['lossy-netem.sh', []],
  'cut-plant' : ['link-cut.sh', ['2']],
  'cut-controller' : ['link-cut.sh', ['3']],
  'cut-clock' : ['link-cut.sh', ['1']],
  'cut-deadline' : ['link-cut.sh', ['3', '1']],   # a step deadline (1 s) below the DDS lease
}
foreach name, cmd : multihost_tests
  test('multihost-' + name, find_program(cmd[0]), args : cmd[1], suite : 'multihost',
    is_parallel : false, timeout : 600,
    env : ['HEXSIM=' + hexsim.full_path(), 'IMPAIR=' + impair.full_path()],
    depends : [hexsim, impair] + service_targets)
endforeach
