# Container tests: the deployment of docker/compose.yaml run for real by podman
# (tests/container/lib.sh), one container per service on an internal network
# in 198.18.0.0/15, on the image docker/build-images makes from the checkout.
# `build` rebuilds that image (its base reused when podman has it); the others
# rebuild it only when the sources changed. They need root and podman
# (scripts/install-deps) and skip (77) without. One at a time.
container_tests = {
  'build' : ['build.sh', []],
  'run' : ['run.sh', []],
  'secure' : ['run.sh', ['secure']],
  'kill-controller' : ['kill.sh', ['controller']],
  'stop' : ['stop.sh', []],
}
foreach name, cmd : container_tests
  test('container-' + name, find_program(cmd[0]), args : cmd[1], suite : 'container',
    is_parallel : false, timeout : 1500, priority : -10,
    env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim])
endforeach
