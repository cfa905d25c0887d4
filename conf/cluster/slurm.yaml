# SLURM through dask-jobqueue (pip install "rotor-mrom[slurm]"). Each SLURM job runs one single-threaded
# dask worker; outputs/ must be on a file system shared with the compute nodes. Everything under `jobqueue`
# is passed to dask_jobqueue.SLURMCluster; adapt queue/account/walltime to your site:
#   python -m pipeline +study=flutter_boundary cluster=slurm cluster.n_workers=16 \
#       cluster.jobqueue.queue=short +cluster.jobqueue.account=myproject
# Each job script starts with lines capping BLAS at blas_threads and dropping dask's MALLOC_TRIM_THRESHOLD_ from
# the worker (pipeline.cluster.slurm_options); a site's jobqueue.job_script_prologue (module load ...) follows them.
kind: slurm
n_workers: 8
threads_per_worker: 1
blas_threads: 1
progress: true
jobqueue:
  queue: normal
  cores: 1
  processes: 1
  memory: 2GB
  walltime: "01:00:00"
