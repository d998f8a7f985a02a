"""Element-test driver: mixed control, named paths, test runner."""

from .run import Result, TestFailure, build_material, run_test

__all__ = ["Result", "TestFailure", "build_material", "run_test"]
