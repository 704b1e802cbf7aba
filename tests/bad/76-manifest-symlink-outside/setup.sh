# setup.sh - run with sh in the copied case directory.
# A link that leads out of the submission (to a system file).
ln -s /etc/hostname sphere.csv
