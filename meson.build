project('hexsim', 'c',
  version : '0.1.0',
  license : 'MIT',
  meson_version : '>= 1.0',
  default_options : ['c_std=gnu11', 'warning_level=2', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')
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
