# Connect to a running dask scheduler, e.g. `dask scheduler` + `dask worker tcp://host:8786 --nthreads 1`
# on any machines that see the same outputs/ folder:  python -m pipeline +study=... cluster=address \
#     cluster.address=tcp://host:8786
kind: address
address: null
progress: true
