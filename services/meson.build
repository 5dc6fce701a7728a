# One executable per co-simulation service, over the shared svc_ layer.
svc_lib = static_library('svc', 'svc_args.c', 'svc_dds.c', 'svc_peer.c', 'svc_msg.c', 'svc_ctl.c',
  'svc_mem.c', 'svc_val.c',
  dependencies : [hexsim_idl_dep, hxcommon_dep, dependency('threads'), dependency('libcrypto')])
svc_dep = declare_dependency(link_with : svc_lib, include_directories : include_directories('.'),
  dependencies : [hexsim_idl_dep, hxcommon_dep, dependency('threads')])

services = {
  'clock' : 'clock.c',
  'plant' : 'plant.c',
  'arm' : 'arm.c',
  'controller-pid' : 'controller_pid.c',
  'controller-template' : 'controller_template.c',
  'controller-cascade' : 'controller_cascade.c',
  'controller-openloop' : 'controller_openloop.c',
  'controller-indi' : 'controller_indi.c',
  'controller-geometric' : 'controller_geometric.c',
  'logger' : 'logger.c',
}
service_exes = {}
foreach name, src : services
  service_exes += {name : executable('hexsim-' + name, src, dependencies : svc_dep,
    install : true, install_dir : get_option('libexecdir') / 'hexsim')}
endforeach
subdir('fastdds')
