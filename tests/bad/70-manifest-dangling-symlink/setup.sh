# setup.sh - run with sh in the copied case directory.
ln -s nowhere.csv sphere.csv
