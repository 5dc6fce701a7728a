# The shipped DDS configurations: copied into the build tree (where the services built there find
# them, beside their own folder) and installed into the data directory (where installed ones do).
foreach f : ['cyclonedds-loopback.xml', 'fastdds-loopback.xml']
  import('fs').copyfile(f)
endforeach
install_data('cyclonedds-loopback.xml', 'fastdds-loopback.xml',
  install_dir : get_option('datadir') / 'hexsim' / 'config')
