# Mutants that change behaviour but that the fast tier (-m "not slow") cannot reach (make mutation,
# experiments/mutation_report.py): the slow test that kills each, and why no fast test can.
# Key: '<module>.<function>: <the mutated line>', or '<module>.<function>: *' for every mutant of a function.
"wsr_ppo.run.export.export_onnx: *": "tests/test_export.py::test_onnx_is_one_file_that_runs_after_being_copied_alone (onnxruntime runs the file against the actor); torch.onnx.export takes ~8 s on its first call in a process (its imports), above the fast tier's ~3 s per test"
"wsr_ppo.run.export._save_onnx: *": "tests/test_export.py::test_onnx_is_one_file_that_runs_after_being_copied_alone and test_onnx_export_prints_nothing (one self-contained file, no output); the ONNX exporter's ~8 s first call, as for export_onnx"
