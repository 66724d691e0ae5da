#!/usr/bin/env bash
# Output files at the edges (es_atomic): a full disk while writing and at
# creation (on a 64 KiB tmpfs, as root), device nodes and FIFOs as -o, -o
# naming the input, symbolic links, signals during a stage, names at
# NAME_MAX. Every case: the right exit status and message, the old file or
# node untouched, no temporary file left.
set -u
cd "$(dirname "$0")/.."
tmp=$(mktemp -d)
mnt=""
cleanup() { [ -n "$mnt" ] && umount "$mnt" 2>/dev/null; rm -rf "$tmp"; }
trap cleanup EXIT
ok() { echo "ok - $*"; }
nok() { echo "not ok - $*"; }
check() { local what=$1; shift; if "$@"; then ok "$what"; else nok "$what"; fi; }
temps() { find "$1" -maxdepth 1 -name '.*.tmp.*' | grep -q .; }
sum() { md5sum < "$1" | cut -d' ' -f1; }
export OMP_NUM_THREADS=1

bin/limitcycle -q -n 64 -o "$tmp/lc.h5" > /dev/null || { nok "bin/limitcycle failed"; exit 1; }
bin/prc -q -n 64 -o "$tmp/prc.h5" > /dev/null || { nok "bin/prc failed"; exit 1; }

# ---- 1, 2. a full disk ---------------------------------------------------------------
if [ "$(id -u)" -eq 0 ] && mkdir "$tmp/full" && mount -t tmpfs -o size=64k tmpfs "$tmp/full" 2>/dev/null; then
  mnt=$tmp/full
  cases=("limitcycle -q -n 4096" "statemap -q -i $tmp/prc.h5 --n-theta1 60 --n-theta2 90"
         "decay -q -i $tmp/prc.h5 --n-d 2000" "greens -q")
  for c in "${cases[@]}"; do
    prog=${c%% *}
    cp "$tmp/lc.h5" "$mnt/old.h5"
    # the greens table is small: leave it less room than it needs
    [ "$prog" = greens ] && head -c 50000 /dev/zero > "$mnt/fill" 2>/dev/null
    before=$(sum "$mnt/old.h5")
    bin/$c -o "$mnt/old.h5" > /dev/null 2> "$tmp/err"
    rc=$?
    check "disk full while writing ($prog): exit 1 (got $rc)" [ "$rc" -eq 1 ]
    check "disk full while writing ($prog): says 'No space left on device' and the path" \
      grep -q "old.h5.*No space left on device" "$tmp/err"
    check "disk full while writing ($prog): old output intact" [ "$(sum "$mnt/old.h5")" = "$before" ]
    check "disk full while writing ($prog): no temporary file" eval '! temps "$mnt"'
    rm -f "$mnt/old.h5" "$mnt/fill"
  done
  head -c 80000 /dev/zero > "$mnt/fill" 2>/dev/null
  bin/limitcycle -q -n 64 -o "$mnt/new.h5" > /dev/null 2> "$tmp/err"
  rc=$?
  check "disk full at creation: exit 1 (got $rc)" [ "$rc" -eq 1 ]
  check "disk full at creation: the real reason" grep -q "No space left on device" "$tmp/err"
  check "disk full at creation: nothing left" eval '[ ! -e "$mnt/new.h5" ] && ! temps "$mnt"'
  umount "$mnt" && mnt=""
else
  ok "# SKIP full-disk cases: need root and a tmpfs mount"
fi

# ---- 3. device nodes and FIFOs -------------------------------------------------------
mkfifo "$tmp/fifo"
nodes=("$tmp/fifo")
if [ "$(id -u)" -eq 0 ] && mknod "$tmp/null" c 1 3 2>/dev/null; then nodes+=("$tmp/null"); fi
for n in "${nodes[@]}"; do
  kind=$(stat -c %F "$n")
  timeout 20 bin/limitcycle -q -n 64 -o "$n" > /dev/null 2> "$tmp/err"
  rc=$?
  check "-o a $kind: exit 2 (got $rc)" [ "$rc" -eq 2 ]
  check "-o a $kind: says it is not a regular file" grep -q "not a regular file" "$tmp/err"
  check "-o a $kind: still a $kind" [ "$(stat -c %F "$n")" = "$kind" ]
done

# ---- 4. -o is the input (by device and inode) -----------------------------------------
cp "$tmp/prc.h5" "$tmp/in.h5"
ln "$tmp/in.h5" "$tmp/hard.h5"
ln -s in.h5 "$tmp/soft.h5"
before=$(sum "$tmp/in.h5")
for o in "$tmp/in.h5" "$tmp/./in.h5" "$tmp/hard.h5" "$tmp/soft.h5"; do
  bin/gamma -q -i "$tmp/in.h5" -o "$o" > /dev/null 2> "$tmp/err"
  rc=$?
  check "gamma -i in.h5 -o ${o#$tmp/}: exit 2 (got $rc)" [ "$rc" -eq 2 ]
  check "gamma -i in.h5 -o ${o#$tmp/}: message names the input" grep -q "is the input file" "$tmp/err"
  check "gamma -i in.h5 -o ${o#$tmp/}: input untouched" [ "$(sum "$tmp/in.h5")" = "$before" ]
done
bin/prc -q -i "$tmp/lc.h5" -o "$tmp/lc.h5" > /dev/null 2>&1
check "prc -i lc.h5 -o lc.h5: exit 2" [ $? -eq 2 ]
bin/limitcycle -q -n 64 --params "$tmp/lc.h5" -o "$tmp/lc.h5" > /dev/null 2>&1
check "--params FILE -o FILE: refused" [ $? -ne 0 ]

# ---- 5. symbolic links: written through, the link stays -----------------------------
mkdir "$tmp/real"
cp "$tmp/lc.h5" "$tmp/real/target.h5"
ln -s real/target.h5 "$tmp/link.h5"
bin/limitcycle -q -n 128 -o "$tmp/link.h5" > /dev/null
check "-o a symlink: the link stays a link" [ -L "$tmp/link.h5" ]
check "-o a symlink: the target has the new content" \
  sh -c "h5dump -H '$tmp/real/target.h5' | grep -q 'SIMPLE { ( 128 )'"
check "-o a symlink: no temporary file in either directory" eval '! temps "$tmp" && ! temps "$tmp/real"'
ln -s real/created.h5 "$tmp/dangling.h5"
bin/limitcycle -q -n 64 -o "$tmp/dangling.h5" > /dev/null
check "-o a dangling symlink: its target is created" [ -f "$tmp/real/created.h5" ]
check "-o a dangling symlink: the link stays" [ -L "$tmp/dangling.h5" ]

# ---- 7. signals during a stage remove the temporary file ------------------------------
for sig in INT TERM HUP; do
  rm -f "$tmp/sig.h5"
  # a background job of a script starts with SIGINT ignored (and a job under
  # nohup with SIGHUP): restore the defaults
  env --default-signal=INT,TERM,HUP bin/statemap -q -i "$tmp/prc.h5" --n-theta1 181 --n-theta2 361 -o "$tmp/sig.h5" > /dev/null 2>&1 &
  pid=$!
  # wait until the temporary file exists (created before the computation)
  for _ in $(seq 100); do ls "$tmp"/.sig.h5.tmp.* > /dev/null 2>&1 && break; sleep 0.02; done
  kill -s "$sig" "$pid"
  wait "$pid" 2> /dev/null
  rc=$?
  check "SIG$sig during statemap: died by the signal (exit $rc)" [ "$rc" -gt 128 ]
  check "SIG$sig during statemap: temporary file removed, no output" \
    eval '! temps "$tmp" && [ ! -e "$tmp/sig.h5" ]'
done
# ---- 8. the text columns of the pipeline: h5cols -o, interrupted while writing ---------
if command -v strace > /dev/null; then
  ( strace -f -o /dev/null -e trace=write -e inject=write:signal=INT:when=1 \
    bin/h5cols -o "$tmp/cols.txt" "$tmp/lc.h5" /phase /x > /dev/null 2>&1 ) 2> /dev/null
  check "h5cols -o interrupted while writing: nothing left" eval '! temps "$tmp" && [ ! -e "$tmp/cols.txt" ]'
else
  ok "# SKIP h5cols interrupted: strace is not installed"
fi
bin/h5cols -o "$tmp/cols.txt" "$tmp/lc.h5" /phase /x
check "h5cols -o: the columns written" [ "$(wc -l < "$tmp/cols.txt")" -ge 64 ]

# ---- 13. a legal file name of 250 bytes -------------------------------------------------
long=$(printf 'a%.0s' $(seq 247)).h5
bin/limitcycle -q -n 64 -o "$tmp/$long" > /dev/null 2> "$tmp/err"
check "a 250-byte file name is written" [ -f "$tmp/$long" ]
check "no temporary file left after all cases" eval '! temps "$tmp"'

# ---- 14. inputs from other writers: an h5jam user block, an h5py string -----------------
ref=$(bin/gamma -q -i "$tmp/prc.h5" | grep '^dGamma')
if command -v h5jam > /dev/null; then
  printf 'a user block' > "$tmp/ub.txt"
  h5jam -i "$tmp/prc.h5" -u "$tmp/ub.txt" -o "$tmp/jam.h5" > /dev/null 2>&1
  check "an input with an h5jam user block is read (same dGamma)" \
    sh -c "[ \"\$(bin/gamma -q -i '$tmp/jam.h5' 2>&1 | grep '^dGamma')\" = '$ref' ]"
else
  ok "# SKIP user block: h5jam is not installed"
fi
if /usr/bin/python3 -c 'import h5py' 2> /dev/null; then
  cp "$tmp/prc.h5" "$tmp/vlen.h5"
  /usr/bin/python3 -c "import h5py,sys; f=h5py.File(sys.argv[1],'r+'); del f.attrs['schema']; f.attrs['schema']='prc'; f.close()" "$tmp/vlen.h5"
  check "a variable-length (h5py) schema attribute is read (same dGamma)" \
    sh -c "[ \"\$(bin/gamma -q -i '$tmp/vlen.h5' 2>&1 | grep '^dGamma')\" = '$ref' ]"
else
  ok "# SKIP h5py string: python3-h5py is not installed"
fi
