# In-process, one task after the other (tests and debugging; pdb works).
kind: sync
n_workers: 1
# this process's BLAS pool while the tasks run (threadpoolctl): one thread, as in every dask worker, is faster
# for this code on 2 cores (pipeline/cluster.py, SyncExecutor); cluster.blas_threads=2 gives BLAS both cores
blas_threads: 1
progress: false
