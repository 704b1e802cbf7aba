# setup.sh - run with sh in the copied case directory.
mkfifo sphere.csv
