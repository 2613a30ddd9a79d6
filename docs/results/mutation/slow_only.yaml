# Mutants that the fast tier (-m "not slow") cannot reach (make mutation, experiments/mutation_report.py),
# with the slow tests that do and why no fast test can. These are not run against the slow tests by
# make mutation; some of them may not change the exported file at all (e.g. an example batch of 3
# instead of 2 under a dynamic batch dimension), so this list does not claim that each is killed.
# Key: '<module>.<function>: <the mutated line>', or '<module>.<function>: *' for every mutant of a function.
"wsr_ppo.run.export.export_onnx: *": "reached by tests/test_export.py::test_onnx_is_one_file_that_runs_after_being_copied_alone (onnxruntime runs the file against the actor) and test_onnx_export_prints_nothing; torch.onnx.export takes ~8 s on its first call in a process (its imports), above the fast tier's ~3 s per test"
"wsr_ppo.run.export.export_gym_onnx: *": "reached by tests/test_gym.py::test_policy_onnx_of_a_gym_run_equals_policy_ts (a Gymnasium run's policy.onnx against its policy.ts); the ONNX exporter's ~8 s first call, as for export_onnx"
"wsr_ppo.run.export._save_onnx: *": "reached by the three ONNX tests above (one self-contained file, no output, the same actions as policy.ts); the ONNX exporter's ~8 s first call, as for export_onnx"
