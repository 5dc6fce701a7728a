# Results a user can trace and open elsewhere: provenance of a run folder (summary.json
# against docs/summary.schema.json, scenario.yaml).
test('provenance', find_program('provenance.sh'), suite : 'results', is_parallel : false,
  timeout : 300, env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim] + service_targets)
# meson install into a DESTDIR, the trees hidden in a mount namespace, traced with strace.
test('install', find_program('install.sh'), suite : 'results', is_parallel : false,
  timeout : 300, depends : [hexsim, libhexsim] + service_targets,
  env : ['HEXSIM=' + hexsim.full_path(), 'MESON=' + find_program('meson').full_path(),
         'BUILD=' + meson.project_build_root(), 'SRC=' + meson.project_source_root(),
         'PREFIX=' + get_option('prefix'), 'LIBDIR=' + get_option('libdir')])
# MCAP export read back by independent readers (npm packages installed into the build directory).
test('mcap', find_program('mcap.sh'), suite : 'results', is_parallel : false, timeout : 300,
  env : ['HEXSIM=' + hexsim.full_path(), 'NPM_DIR=' + meson.project_build_root() / 'npm'],
  depends : [hexsim] + service_targets)
# hexsim echo watching a run over DDS (loopback configuration).
test('echo', find_program('echo.sh'), suite : 'results', is_parallel : false, timeout : 300,
  env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim] + service_targets)
