# Unit tests of common/ (in process, no DDS): one folder per library, as in common/, each test
# linked with the library it exercises (and so with the layers below it).
unit_tests = {
  'fmt' : {'fmt' : [hx_fmt_dep, m_dep]},
  'kin' : {'math' : hx_kin_dep, 'arm' : hx_kin_dep, 'quad' : hx_kin_dep},
  'model' : {'rotor' : hx_model_dep, 'dyn' : hx_model_dep, 'integ' : hx_model_dep,
            'wind' : hx_scen_dep},
  'signal' : {'traj' : hx_signal_dep, 'metrics' : hx_signal_dep},
  'laws' : {'pid' : hx_laws_dep, 'alloc' : hx_scen_dep, 'openloop' : hx_laws_dep,
            'cascade' : hx_ctl_dep, 'indi' : hx_study_dep,
            'geometric' : hx_study_dep},
  'yaml' : {'ytree' : hx_yaml_dep, 'yparse' : hx_yaml_dep, 'yoverlay' : hx_yaml_dep,
             'yemit' : hx_yaml_dep, 'yschema' : hx_yaml_dep},
  'scenario' : {'scenario' : hx_scen_dep},
  'sim' : {'msg' : hx_sim_dep, 'plantsim' : hx_sim_dep, 'armsim' : hx_sim_dep,
           'records' : hx_sim_dep, 'validate' : hx_ctl_dep, 'coupling' : hx_ctl_dep},
  'ctl' : {'ctl' : hx_ctl_dep, 'ctl_pid' : hx_ctl_dep},
  'cosim' : {'cosim' : hx_cosim_dep},
  'ident' : {'pendulum' : hx_ident_dep, 'fit' : hx_ident_dep},
  'study' : {'tune' : hx_study_dep, 'compare' : hx_study_dep, 'sweep' : hx_study_dep},
}
inc_unit = include_directories('.', '..')
foreach layer, tests : unit_tests
  foreach name, dep : tests
    exe = executable('test_' + name, layer / 'test_' + name + '.c', dependencies : dep,
      include_directories : inc_unit)
    test(name, exe, suite : name == 'sweep' ? ['unit', 'sweep'] : 'unit', timeout : 300,
      workdir : meson.project_source_root())
  endforeach
endforeach
