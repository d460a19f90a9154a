# Google Benchmark suites
