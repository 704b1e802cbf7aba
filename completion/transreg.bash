# transreg.bash - bash completion for transreg(1).
# Installed as share/bash-completion/completions/transreg; or source it.
# Completes the global options, the commands, each command's options (read
# from 'transreg COMMAND --help', so they follow the program), the export
# formats (from 'transreg export --list') and product slugs, with @VERSION
# once an @ is typed (from 'transreg list', on the registry named by --db,
# else $TRANSREG_DB, else ./transreg.db, when it is readable).  Needs
# nothing from the bash-completion package.

# The program to ask: the one being completed, when it can be run.
_transreg_prog()
{
	local p=${COMP_WORDS[0]}
	p=${p/#\~/$HOME}
	if [[ -n $p ]] && command -v -- "$p" >/dev/null 2>&1; then
		printf '%s\n' "$p"
	else
		printf 'transreg\n'
	fi
}

# The registry given on the command line, else $TRANSREG_DB, else
# transreg.db; empty when it cannot be read.
_transreg_db()
{
	local i db=${TRANSREG_DB:-transreg.db}

	for ((i = 1; i < COMP_CWORD; i++)); do
		case ${COMP_WORDS[i]} in
		--db) db=${COMP_WORDS[i + 1]} ;;
		--db=*) db=${COMP_WORDS[i]#--db=} ;;
		esac
	done
	db=${db/#\~/$HOME}
	case $db in
	postgresql://* | postgres://*) printf '%s\n' "$db" ;;
	*) [[ -r $db ]] && printf '%s\n' "$db" ;;
	esac
}

# PRODUCT, or PRODUCT@1 .. PRODUCT@N once the word has an @.
_transreg_products()
{
	local prog=$1 cur=$2 db line slug n v
	local -a words=()

	db=$(_transreg_db)
	[[ -n $db ]] || return 0
	while read -r line _; do
		slug=${line%@*}
		n=${line##*@}
		[[ -n $slug && $n =~ ^[0-9]+$ ]] || continue
		if [[ $cur == *@* ]]; then
			for ((v = 1; v <= n; v++)); do
				words+=("$slug@$v")
			done
		else
			words+=("$slug")
		fi
	done < <("$prog" --db "$db" list 2>/dev/null)
	COMPREPLY+=($(compgen -W "${words[*]}" -- "$cur"))
}

# The export formats; 'export --list' needs a registry, so without one
# the formats the manual names are offered.
_transreg_formats()
{
	local prog=$1 db out

	db=$(_transreg_db)
	if [[ -n $db ]]; then
		out=$("$prog" --db "$db" export --list 2>/dev/null |
		    cut -d' ' -f1)
	fi
	[[ -n $out ]] || out="trans-normal trans-diffuse transdata bsdf-xml
json bundle scene"
	printf '%s\n' "$out"
}

_transreg()
{
	local cur=${COMP_WORDS[COMP_CWORD]} prev=
	local prog i cmd= usage opts
	COMPREPLY=()
	((COMP_CWORD > 0)) && prev=${COMP_WORDS[COMP_CWORD - 1]}
	prog=$(_transreg_prog)

	# The command: the first word after the global options.
	for ((i = 1; i < COMP_CWORD; i++)); do
		case ${COMP_WORDS[i]} in
		--db | --token) ((i++)) ;;
		-*) ;;
		*) cmd=${COMP_WORDS[i]}; break ;;
		esac
	done

	if [[ -z $cmd ]]; then
		if [[ $prev == --db ]]; then
			COMPREPLY=($(compgen -f -- "$cur"))
		elif [[ $prev == --token ]]; then
			return 0
		elif [[ $cur == -* ]]; then
			COMPREPLY=($(compgen -W "--db --token -v --verbose -h --help" \
			    -- "$cur"))
		else
			COMPREPLY=($(compgen -W "$("$prog" --help 2>/dev/null |
			    sed -n '/^commands:/,/^$/s/^  \([a-z][a-z-]*\) .*/\1/p')" \
			    -- "$cur"))
		fi
		return 0
	fi

	# Option arguments.
	case $prev in
	--format)
		COMPREPLY=($(compgen -W "$(_transreg_formats "$prog")" -- "$cur"))
		return 0 ;;
	--out)
		if [[ $cmd == capture ]]; then
			COMPREPLY=($(compgen -f -- "$cur"))
		else
			COMPREPLY=($(compgen -d -- "$cur"))
		fi
		return 0 ;;
	--release)
		_transreg_products "$prog" "$cur"
		return 0 ;;
	--files | --verify | --replay | --key)
		COMPREPLY=($(compgen -f -- "$cur"))
		return 0 ;;
	--profile)
		COMPREPLY=($(compgen -W default -- "$cur") \
		    $(compgen -f -X '!*.json' -- "$cur") $(compgen -d -- "$cur"))
		return 0 ;;
	--role)
		COMPREPLY=($(compgen -W "admin reviewer manufacturer" -- "$cur"))
		return 0 ;;
	--device | --serial | --angles | --reports | --timeout | --reason | \
	    --override | --superseded-by | --name | --manufacturer | \
	    --listen | --threads | --max-upload | --per-address | \
	    --head-timeout | --body-timeout | --trust)
		return 0 ;;
	esac

	if [[ $cur == -* ]]; then
		usage=$("$prog" "$cmd" --help 2>/dev/null | head -n 1)
		opts=$(printf '%s\n' "${usage#*"$cmd"}" |
		    grep -o -- '--*[a-z][a-z-]*' | sort -u)
		COMPREPLY=($(compgen -W "$opts --help" -- "$cur"))
		return 0
	fi

	case $cmd in
	show | check | report | export | diff | compare)
		_transreg_products "$prog" "$cur" ;;
	submit)
		COMPREPLY=($(compgen -f -X '!*.json' -- "$cur") \
		    $(compgen -d -- "$cur")) ;;
	capture)
		[[ $prev == capture ]] &&
		    COMPREPLY=($(compgen -W sphere -- "$cur")) ;;
	manifest)
		if [[ $prev == manifest ]]; then
			COMPREPLY=($(compgen -W init -- "$cur"))
		else
			COMPREPLY=($(compgen -f -- "$cur"))
		fi ;;
	token)
		[[ $prev == token ]] &&
		    COMPREPLY=($(compgen -W "create list revoke" -- "$cur")) ;;
	mirror)
		[[ $prev == mirror ]] &&
		    COMPREPLY=($(compgen -W "pull list" -- "$cur")) ;;
	key)
		[[ $prev == key ]] &&
		    COMPREPLY=($(compgen -W "init rotate show list" -- "$cur")) ;;
	review)
		if [[ $prev == review ]]; then
			COMPREPLY=($(compgen -W "approve reject withdraw retract log queue" \
			    -- "$cur"))
		else
			_transreg_products "$prog" "$cur"
		fi ;;
	help)
		[[ $prev == help ]] &&
		    COMPREPLY=($(compgen -W "$("$prog" --help 2>/dev/null |
		    sed -n '/^commands:/,/^$/s/^  \([a-z][a-z-]*\) .*/\1/p')" \
		    -- "$cur")) ;;
	esac
	return 0
}

complete -F _transreg transreg
