# setup.sh - run with sh in the copied case directory.
truncate -s 65M sphere.csv
