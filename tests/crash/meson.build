# Crash tests: SIGKILL of each service mid-run, and SIGINT / SIGTERM to
# `hexsim run`, on the loopback configuration (tests/crash/lib.sh). One at a time.
crash_tests = {
  'kill-clock' : ['kill.sh', 'clock'],
  'kill-plant' : ['kill.sh', 'plant'],
  'kill-arm' : ['kill.sh', 'arm'],
  'kill-controller' : ['kill.sh', 'controller'],
  'kill-logger' : ['kill.sh', 'logger'],
  'sigint' : ['signal.sh', 'INT'],
  'sigterm' : ['signal.sh', 'TERM'],
  'grandchildren' : ['grandchildren.sh', ''],
}
foreach name, cmd : crash_tests
  test('crash-' + name, find_program(cmd[0]), args : [cmd[1]], suite : 'crash',
    is_parallel : false, timeout : 300,
    env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim] + service_targets)
endforeach
