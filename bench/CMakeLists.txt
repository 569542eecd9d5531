# Google Benchmark executables (added per module).
