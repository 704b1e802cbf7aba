# setup.sh - run with sh in the copied case directory: 40 PAB-Opto files
# f00..f39 at theta_in 0, 2, ..., 78 (more than the reader parses in one
# batch), made from btdf/a.txt; f37 gets the 'nan' of btdf/b.txt's line 11.
i=0
while [ $i -lt 40 ]; do
	f=$(printf 'btdf/f%02d.txt' $i)
	src=btdf/a.txt
	[ $i -eq 37 ] && src=btdf/b.txt
	sed "s/^#intheta .*/#intheta $((2 * i))/" $src >$f
	i=$((i + 1))
done
rm btdf/a.txt btdf/b.txt
