# Results a user can trace and open elsewhere: provenance of a run folder (summary.json
# against docs/summary.schema.json, scenario.yaml).
test('provenance', find_program('provenance.sh'), suite : 'results', is_parallel : false,
  timeout : 300, env : ['HEXSIM=' + hexsim.full_path()], depends : [hexsim] + service_targets)
