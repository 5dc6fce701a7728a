project('hexsim', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 1.0',
  default_options : ['c_std=gnu11', 'warning_level=2', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')

# -Dfuzz=true: every object carries libFuzzer's coverage hooks and the sanitizers, so the
# libraries the fuzz targets exercise are checked too (tests/fuzz/meson.build links libFuzzer).
fuzz = get_option('fuzz')
if fuzz
  if cc.get_id() != 'clang'
    error('-Dfuzz=true needs clang as the C compiler (CC=clang meson setup build-fuzz -Dfuzz=true)')
  endif
  fuzz_sanitize = ['-fsanitize=address,undefined', '-fno-sanitize-recover=undefined']
  add_project_arguments(fuzz_sanitize + ['-fsanitize=fuzzer-no-link', '-fno-omit-frame-pointer',
    '-g'], language : 'c')
  add_project_link_arguments(fuzz_sanitize, language : 'c')
endif
m_dep = cc.find_library('m')
sundials_dep = dependency('SUNDIALS', method : 'cmake',
  modules : ['SUNDIALS::cvode_shared', 'SUNDIALS::nvecserial_shared',
             'SUNDIALS::sunmatrixdense_shared', 'SUNDIALS::sunlinsoldense_shared'])
fyaml_dep = dependency('libfyaml', method : 'pkg-config')
dds_dep = dependency('CycloneDDS', method : 'pkg-config')
idlc = find_program('idlc')

# The shipped Cyclone DDS configuration: loopback only, unicast discovery.
dds_config = meson.project_source_root() / 'config' / 'cyclonedds-loopback.xml'

subdir('common')
subdir('idl')
subdir('services')
subdir('cli')

# build/hexsim: the command users type.
hexsim = executable('hexsim', hexsim_sources, c_args : hexsim_c_args,
  dependencies : [hxcommon_dep, svc_dep], install : true)

subdir('tests')
if fuzz
  subdir('tests/fuzz')
endif
