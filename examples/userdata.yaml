# Point the experimental-analysis figures at the example dataset (see config/README.md).
experiments: {data_dir: examples/experiments, bootstrap: 50}
