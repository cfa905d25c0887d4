# dask LocalCluster on this machine: worker processes with one thread each and BLAS capped at one thread.
kind: local
n_workers: 2
threads_per_worker: 1
blas_threads: 1
progress: true
