#!/usr/bin/env bash
# Every kind of bad input gets exit code 2 and one message naming the file, line and key, and
# nothing is run or written.
# usage: bad_input.sh ICEDEM SCENARIO WORKDIR
set -u
icedem=$1 scenario=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
failures=0
source "$(dirname "$0")/expect_exit_2.sh"  # expect REGEX ARGS...
# writes the scenario with `sed` expression $2 applied into $work/$1.toml
variant() { sed -e "$2" "$scenario" > "$work/$1.toml"; }

variant malformed 's/^length = 0.6/length = = 0.6/'
expect 'malformed.toml:6: malformed TOML' check "$work/malformed.toml"
variant typo 's/^thickness =/thicknes =/'
expect "typo.toml:8: key 'ice.thicknes': unknown key; did you mean 'ice.thickness'\?" check "$work/typo.toml"
variant type 's/^width = 0.4/width = "wide"/'
expect "type.toml:7: key 'ice.width': cannot read \"wide\" as a length" check "$work/type.toml"
variant mass 's/^particle_diameter = "32 mm"/&\nmass_model = "prism"/'
expect "mass.toml:10: key 'ice.mass_model': 'prism' is not one of: sphere, solid" check "$work/mass.toml"
variant plate '$a [water]\nplate_added_mass = true'
expect "plate.toml:29: key 'water.plate_added_mass': the plate added mass acts on the cells of the solid mass model" check "$work/plate.toml"
variant unit 's/^thickness = "32 mm"/thickness = "32 kg"/'
expect "unit.toml:8: key 'ice.thickness': unit 'kg' is not a length unit" check "$work/unit.toml"
variant missing '/^particle_diameter/d'
expect "missing.toml: key 'ice.particle_diameter': missing required value" check "$work/missing.toml"
variant negative 's/^width = 0.4/width = -0.4/'
expect "negative.toml:7: key 'ice.width': must be positive" check "$work/negative.toml"
variant zero 's/^duration = 0.25/duration = 0/'
expect "zero.toml:21: key 'run.duration': must be positive" check "$work/zero.toml"
variant nonfinite 's/^velocity = 0.5/velocity = nan/'
expect "nonfinite.toml:18: key 'structure.velocity': value is not finite" check "$work/nonfinite.toml"
expect "key 'contact.friction': 11 is outside \[0, 10\]" check "$scenario" --set contact.friction=11
expect "key 'wall_contact.restitution': 0 is outside \(0, 1\]" check "$scenario" --set wall_contact.restitution=0
expect "key 'structure.height': the cone does not reach the water surface" check "$scenario" --set structure.height=0.05
expect "error: --set ice.lenght=1: key 'ice.lenght': unknown key; did you mean 'ice.length'" check "$scenario" --set ice.lenght=1
expect "expected KEY=VALUE" check "$scenario" --set ice.length
# bond strength scatter: the shape parameter's range, and a shape key of another distribution
weibull=(--set bond.strength_distribution=weibull)
expect "key 'bond.weibull_modulus': 0 is outside \[1, 1000\]" check "$scenario" "${weibull[@]}" --set bond.weibull_modulus=0
expect "key 'bond.weibull_modulus': 0.001 is outside \[1, 1000\]" check "$scenario" "${weibull[@]}" --set bond.weibull_modulus=0.001
expect "key 'bond.weibull_modulus': missing required value" check "$scenario" "${weibull[@]}"
expect "key 'bond.strength_cv': 0.7 is outside \(0, 0.5\]" check "$scenario" --set bond.strength_distribution=normal --set bond.strength_cv=0.7
expect "key 'bond.strength_cv': applies only to bond.strength_distribution = \"normal\", not \"weibull\"" check "$scenario" "${weibull[@]}" --set bond.weibull_modulus=5 --set bond.strength_cv=0.1
expect "key 'bond.weibull_modulus': applies only to bond.strength_distribution = \"weibull\", not \"constant\"" check "$scenario" --set bond.weibull_modulus=5
expect "cannot open the scenario file" check "$work/no-such-file.toml"
# keys that once passed without a word: a jitter that unbonds a random packing, a scatter that
# could start the structure beside the sheet
expect "key 'ice.position_jitter': applies to the lattice packings \(square, hexagonal\)" check "$scenario" --set ice.packing=random --set ice.position_jitter=0.2
expect "key 'structure.lateral_scatter': 1e\+06 m could move the structure beyond the sheet's half width, 0.2 m" check "$scenario" --set structure.lateral_scatter=1e6
# `run` validates before it creates anything
expect "key 'ice.thicknes'" run "$work/typo.toml" --out "$work/never"
[ ! -e "$work/never" ] || { echo "FAIL: a bad scenario created its output folder"; failures=$((failures + 1)); }
# output folders are not overwritten
mkdir -p "$work/existing"
expect "option '--out': output folder '.*existing' exists; use --force" run "$scenario" --out "$work/existing"
touch "$work/existing/notes.txt"
expect "holds 'notes.txt', which icedem did not write" run "$scenario" --out "$work/existing" --force
[ -e "$work/existing/notes.txt" ] || { echo "FAIL: --force deleted a file it did not write"; failures=$((failures + 1)); }
expect "holds no checkpoint" run --resume --out "$work/existing"
expect "cannot change a scenario on --resume" run --resume --out "$work/existing" --set ice.length=1
# a damaged checkpoint is refused with the file named
"$icedem" run "$scenario" --out "$work/damaged" --duration 0.01 --quiet
printf 'XXXX' | dd of="$work/damaged/checkpoint.bin" bs=1 seek=100 conv=notrunc status=none
expect "checkpoint.bin.*(corrupt|checksum)" run --resume --out "$work/damaged" --duration 0.02
grep -q '^duration = 0.01$' "$work/damaged/scenario.resolved.toml" ||
  { echo "FAIL: a refused resume changed the resolved scenario"; failures=$((failures + 1)); }
# values that would overflow or exhaust the machine
expect "key 'contact.friction': 9007199254740992 is outside \[0, 10\]" check "$scenario" --set contact.friction=9007199254740993
expect "key 'ice.particle_diameter': the sheet would hold about .* particles" check "$scenario" --set ice.length=1e11
expect "key 'bond.gap_tolerance': .* is outside \[0, 0.016\]" check "$scenario" --set bond.gap_tolerance=10
expect "key 'ice.density': ice of 1000 kg/m\^3 does not float" check "$scenario" --set ice.density=1000
expect "^icedem: error: --duration: must be a positive number, not nan" run "$scenario" --out "$work/nan" --duration nan
expect "key 'run.time_step': 0.002 s exceeds this model's stability limit" check "$scenario" --set run.time_step=2e-3 --set output.force_interval=2e-3
expect "a key is names joined by dots" check "$scenario" --set ice..length=1
expect "this scenario has one structure: its keys are structure.KEY" check "$scenario" --set structure.x.y=1
variant dotted 's/^\[run\]/"contact.friction" = 7.5\n[run]/'
expect "dotted.toml:[0-9]+: key 'structure.contact.friction': unknown key: a quoted key with a dot" check "$work/dotted.toml"
variant emptystructure '/^kind = "cone"/,/^velocity = 0.5/d'
expect "key 'structure': the \[structure\] table is empty" check "$work/emptystructure.toml"
variant badname 's/^kind = "cone"/kind = "cone"\nname = "cone.1"/'
expect "key 'structure.name': 'cone.1': a structure name is" check "$work/badname.toml"
# two structures: structure.KEY is ambiguous, and a misspelt name gets a suggestion
sed -e 's/^\[structure\]/[structure.alpha]/' "$scenario" > "$work/two.toml"
printf '[structure.beta]\nkind = "cylinder"\ndiameter = 0.1\nposition = [-0.2, 0.15, 0.0]\n' >> "$work/two.toml"
"$icedem" check "$work/two.toml" > /dev/null || { echo "FAIL: two.toml"; failures=$((failures + 1)); }
expect "several structures \(alpha, beta\): name one, as structure.NAME.velocity" check "$work/two.toml" --set structure.velocity=1
expect "no structure 'alpah' .*did you mean 'alpha'" check "$work/two.toml" --set structure.alpah.velocity=1
# --force keeps the previous results when the new scenario is bad
"$icedem" run "$scenario" --out "$work/previous" --duration 0.01 --quiet
expect "key 'ice.density'" run "$scenario" --out "$work/previous" --force --set ice.density=1000
[ -s "$work/previous/forces.csv" ] || { echo "FAIL: --force with a bad scenario deleted the previous results"; failures=$((failures + 1)); }
# resume: a shorter duration, an edited scenario, a cut forces.csv
expect "the run is at t = .* already: give a longer duration" run --resume --out "$work/previous" --duration 0.005
cp -r "$work/previous" "$work/edited"
sed -i 's/^seed = 1$/seed = 7/' "$work/edited/scenario.resolved.toml"
expect "scenario.resolved.toml: changed since the checkpoint" run --resume --out "$work/edited" --duration 0.02
cp -r "$work/previous" "$work/cut"
head -c 100 "$work/previous/forces.csv" > "$work/cut/forces.csv"
expect "forces.csv: shorter than the .* bytes it had at the checkpoint" run --resume --out "$work/cut" --duration 0.02
# and the refused resume changed nothing: the status and the files of the run stand
cmp -s "$work/cut/summary.json" "$work/previous/summary.json" && [ "$(ls "$work/cut")" = "$(ls "$work/previous")" ] ||
  { echo "FAIL: a refused resume changed the run's summary or analysis"; failures=$((failures + 1)); }
[ "$failures" -eq 0 ] && echo PASS
exit "$failures"
