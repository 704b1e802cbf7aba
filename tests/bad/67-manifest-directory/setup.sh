# setup.sh - run with sh in the copied case directory.
mkdir sphere.csv
