# Crash tests: SIGKILL and SIGSTOP of each service mid-run, a plant stuck computing, SIGINT /
# SIGTERM to `hexsim run`, a full disk, a controller command's own children, on the loopback
# configuration (tests/crash/lib.sh). One at a time.
crash_tests = {
  'kill-clock' : ['kill.sh', 'clock'],
  'kill-plant' : ['kill.sh', 'plant'],
  'kill-arm' : ['kill.sh', 'arm'],
  'kill-controller' : ['kill.sh', 'controller'],
  'kill-logger' : ['kill.sh', 'logger'],
  'sigint' : ['signal.sh', 'INT'],
  'sigterm' : ['signal.sh', 'TERM'],
  'grandchildren' : ['grandchildren.sh', ''],
  'disk-full' : ['disk-full.sh', ''],
  'freeze-clock' : ['freeze.sh', 'clock'],
  'freeze-plant' : ['freeze.sh', 'plant'],
  'freeze-controller' : ['freeze.sh', 'controller'],
  'freeze-logger' : ['freeze.sh', 'logger'],
  'stuck-plant' : ['stuck.sh', ''],
}
foreach name, cmd : crash_tests
  test('crash-' + name, find_program(cmd[0]), args : [cmd[1]], suite : 'crash',
    is_parallel : false, timeout : 300,
    env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim] + service_targets)
endforeach
