project('hexsim', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 1.0',
  default_options : ['c_std=gnu11', 'warning_level=2', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')

# No fused multiply-add contraction: a * b + c rounds twice everywhere, so results are the same
# bits on every target (x86-64's baseline has no FMA; a build for a CPU that has one, or another
# architecture, would otherwise round differently and break byte-identical runs across hosts).
add_project_arguments(cc.get_supported_arguments('-ffp-contract=off'), language : 'c')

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

# The shipped DDS configurations (loopback only, unicast discovery), found from the executables.
subdir('config')
subdir('common')
subdir('idl')
subdir('services')
subdir('cli')

# build/hexsim: the command users type.
hexsim = executable('hexsim', hexsim_sources, c_args : hexsim_c_args,
  dependencies : [hxcommon_dep, svc_dep], install : true)
subdir('lib')

# Installed: hexsim in bindir, the services in libexecdir/hexsim, and in datadir/hexsim the DDS
# configurations, the scenarios, the IDL and the summary's schema; man pages made from --help,
# bash completion, and the library's examples.
hexsim_data = get_option('datadir') / 'hexsim'
install_subdir('scenarios', install_dir : hexsim_data)
install_data('idl' / 'hexsim.idl', install_dir : hexsim_data / 'idl')
install_data('docs' / 'summary.schema.json', install_dir : hexsim_data)
install_data('scripts' / 'hexsim-completion.bash', rename : 'hexsim',
  install_dir : get_option('datadir') / 'bash-completion' / 'completions')
install_data('examples' / 'run_scenario.c', 'examples' / 'run_scenario.py',
  install_dir : get_option('datadir') / 'doc' / 'hexsim' / 'examples')
help2man = find_program('help2man', required : false)
if help2man.found()
  man_page = find_program('scripts' / 'man-page')
  foreach sub : ['-', 'run', 'massprops', 'report', 'pendulum', 'fit-geometry', 'tune', 'compare',
                 'security', 'export', 'echo', 'sweep']
    page = sub == '-' ? 'hexsim.1' : 'hexsim-' + sub + '.1'
    custom_target(page, output : page, command : [man_page, hexsim, sub, '@OUTPUT@'],
      depends : hexsim, build_by_default : true, install : true,
      install_dir : get_option('mandir') / 'man1')
  endforeach
else
  message('no man pages: help2man not found (scripts/install-deps installs it)')
endif

subdir('tests')
if fuzz
  subdir('tests/fuzz')
endif
