# Bad input, one case per entry: the command line (after `benchsuite`), a substring of the one-line error
# it must print, and why. Every case must exit 2 and leave the store unchanged. {store} is a store that
# holds one recorded run; {tmp} a fresh folder; {bad_json} / {bad_record} / {bad_yaml} files written by
# the test; {edited} a results folder whose one record's hyper-parameters were edited under its fingerprint;
# {legacy} a store of an older schema; {bad_plugins} a folder of broken and hostile plugins (put it on
# PYTHONPATH with `env:`; `warning:` is then a line the disabled plugin's warning must contain; `skipped:` a
# line an incompatible pairing's reason must contain);
# {hostile}/NAME.jsonl a results file whose one line is wrong in one way (NAME: see `hostile_files` in
# tests/test_bad_inputs.py), {hostile}/NAME/ a results folder holding only that file, and
# {hostile}/{nan,not-json,path-task}.sqlite stores whose one record was written past the store's checks.
# `docs/errors.md` is generated from this file (a test keeps it current).
- args: [evaluate, --plugin, lqrr, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  error: "unknown algorithm 'lqrr': did you mean 'lqr'?"
  why: an unknown algorithm id
- args: [evaluate, --plugin, lqr, --task, noisy-cartpol-v0, --budget, smoke, --store, "{store}"]
  error: "did you mean 'noisy-cartpole-v0'?"
  why: an unknown task id
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --protocol, nosy, --budget, smoke, --store, "{store}"]
  error: "did you mean 'noisy'?"
  why: an unknown protocol
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --protocol, "noisy,nosy", --budget, smoke, --store, "{store}"]
  error: "did you mean 'noisy'?"
  why: one bad protocol in a list
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smok, --store, "{store}"]
  error: "did you mean 'smoke'?"
  why: an unknown budget
- args: [evaluate, --plugin, ppo, --task, obstacle-course-humanoid-v1, --protocol, static, --budget, 5m, --store, "{store}"]
  error: "budget '5m' names no steps for protocol 'static'; it is for 'randomized'"
  why: a budget for some protocols only, asked for another
- args: [evaluate, --plugin, ppo, --task, obstacle-course-walker-v0, --regime, no-obstacle, --budget, smoke, --store, "{store}"]
  error: "did you mean 'no-obstacle-obs'?"
  why: an unknown observation regime
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --interface, dirct, --budget, smoke, --store, "{store}"]
  error: "did you mean 'direct'?"
  why: an unknown action interface
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --seeds, "0", --store, "{store}"]
  error: "--seeds must be at least 1"
  why: zero seeds
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --seeds, "-3", --store, "{store}"]
  error: "--seeds must be at least 1"
  why: negative seeds
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --seed, "-1", --store, "{store}"]
  error: "--seed takes integers from 0 to 2**32 - 1 (got -1)"
  why: a negative seed
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --seed, one, --store, "{store}"]
  error: "invalid int value: 'one'"
  why: a seed that is not a number
- args: [evaluate, --plugin, sac, --task, noisy-cartpole-v0, --checkpoint-every, "0", --store, "{store}"]
  error: "--checkpoint-every must be positive minutes, a finite number (got 0)"
  why: checkpoints every zero minutes
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --workers, "0", --store, "{store}"]
  error: "--workers must be at least 1"
  why: zero workers
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --timeout, "0", --store, "{store}"]
  error: "--timeout must be positive"
  why: a zero timeout
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --timeout, "-5", --store, "{store}"]
  error: "--timeout must be positive"
  why: a negative timeout
- args: [evaluate, --plugin, rma, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  error: "nothing to run: no compatible algorithm x task pair"
  why: an algorithm incompatible with the task (the reason is printed above the error)
- args: [evaluate, --plugin, dqn, --task, drone-mapping-multi-v0, --budget, smoke, --store, "{store}"]
  error: "nothing to run: no compatible algorithm x task pair"
  skipped: "dqn handles discrete actions; drone-mapping-multi-v0's 'discrete' interface has multi-discrete actions"
  why: an algorithm for one discrete choice on a team's joint move (it was planned, then failed inside SB3)
- args: [evaluate, --plugin, "bc,dagger", --task, noisy-cartpole-v1, --interface, pd, --budget, smoke, --store, "{store}"]
  error: "nothing to run: no compatible algorithm x task pair"
  skipped: "bc needs noisy-cartpole-v1's expert, which serves only the direct interface, not 'pd'"
  why: imitation on an interface the task's expert does not serve (it was planned, then failed at training)
- args: [evaluate, --plugin, "all", --task, noisy-cartpole-v1, --interface, "all,pd", --budget, smoke, --store, "{store}"]
  error: "unknown interface 'all'"
  why: all mixed with names in --interface (all stands alone)
- args: [evaluate, --task, noisy-cartpole-v0]
  error: "the following arguments are required: --algorithm/--plugin/-p"
  why: a missing required option
- args: [evaluate, --plugin, lqr, --bogus]
  error: "unrecognized arguments: --bogus"
  why: an unknown option
- args: [list, taskz]
  error: "invalid choice: 'taskz'"
  why: an unknown listing
- args: [frobnicate]
  error: "invalid choice: 'frobnicate'"
  why: an unknown command
- args: [show, noisy-cartpol-v0]
  error: "did you mean 'noisy-cartpole-v0'?"
  why: a card of an unknown task
- args: [runs, show, no/such/key, --store, "{store}"]
  error: "unknown run 'no/such/key'"
  why: an unknown run key
- args: [runs, show, --store, "{store}"]
  error: "`benchsuite runs show` needs a KEY"
  why: a missing run key
- args: [runs, --status, done, --store, "{store}"]
  error: "invalid choice: 'done'"
  why: an unknown run status
- args: [import, "{bad_json}", --store, "{store}"]
  error: ":2: not JSON"
  why: a results file with a line that is not JSON (named by file and line)
- args: [import, "{bad_record}", --store, "{store}"]
  error: ":1: invalid run record at"
  why: a record that violates the schema (named by file, line and field)
- args: [import, "{tmp}/missing.jsonl", --store, "{store}"]
  error: "missing.jsonl: No such file or directory; pass the path of a *.jsonl file"
  why: a results file that does not exist
- args: [import, "{edited}/noisy-cartpole-v0.jsonl", --store, "{store}"]
  error: "the record was edited: re-run it"
  why: a record whose hyper-parameters disagree with its fingerprint (it would join another row)
- args: [leaderboard, --check, --results, "{edited}", --out, "{tmp}/board"]
  error: "the record was edited: re-run it"
  why: the leaderboard from a results file with an edited record
- args: [evaluate, --plugin, ppo, --task, cheetah-v0, --table, zo, --budget, smoke, --store, "{store}"]
  error: "unknown hyper-parameter table 'zo' for ppo on cheetah-v0: did you mean 'zoo'?"
  why: an unknown hyper-parameter table
- args: [leaderboard, --results, "{tmp}/nowhere"]
  error: "does not exist; pass --results DIR"
  why: a results folder that does not exist
- args: [leaderboard, --task, cheetah-v9, --out, "{tmp}/board"]
  error: "did you mean 'cheetah-v0'?"
  why: a leaderboard of an unknown task
- args: [compare, model-based, dqm, --task, drone-mapping-v0]
  error: "did you mean 'dqn'?"
  why: comparing with an algorithm that has no recorded runs there
- args: [compare, model-based, dqn, --task, drone-mapping-v0, --protocol, held-out]
  error: "did you mean 'held-out-maps'?"
  why: comparing on an unknown protocol
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --store, "/proc/benchsuite/runs.sqlite"]
  error: "cannot open results store /proc/benchsuite/runs.sqlite"
  why: a store that cannot be created
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --store, "{bad_yaml}"]
  error: "cannot open results store"
  why: a store path that is not an SQLite file
- args: [new-plugin, "Bad Name", --dir, "{tmp}"]
  error: "plugin name 'Bad Name': use lower-case letters"
  why: a plugin name that is not a valid id
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --render, --workers, "-1", --store, "{store}"]
  error: "--workers must be at least 1"
  why: negative workers
- args: [evaluate, --plugin, dupe-algo, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "algorithm 'lqr' from plugin 'bad_duplicate' is already registered by plugin 'baselines'"
  error: "unknown algorithm 'dupe-algo'"
  why: a plugin registering an id another plugin owns (it is disabled whole; the warning says why)
- args: [evaluate, --plugin, signature-algo, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "hook with a wrong signature: Argument(s) {'colour'} are declared in the hookimpl"
  error: "disabled plugin(s), see the warnings above: bad_algo_name, bad_budget, bad_duplicate, bad_hook, bad_import, bad_names, bad_not_spec, bad_signature"
  why: a plugin hook with a wrong signature
- args: [evaluate, --plugin, crash-algo, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "failed to import 'bad_plugins.crash': RuntimeError: this plugin crashes at import"
  error: "unknown algorithm 'crash-algo'"
  why: a plugin that crashes at import
- args: [evaluate, --plugin, malformed-yaml, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "hyper-parameter file 'bad_plugins:malformed.yml' is not valid YAML"
  why: a hyper-parameter file that is not YAML
- args: [evaluate, --plugin, list-yaml, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "hyper-parameters 'bad_plugins:a_list.yml' must map task ids (or 'default') to mappings"
  why: a hyper-parameter file of the wrong shape
- args: [evaluate, --plugin, typo-sac, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "unknown hyper-parameter 'learning_rat' for typo-sac on noisy-cartpole-v0: did you mean 'learning_rate'?"
  why: an unknown hyper-parameter key
- args: [evaluate, --plugin, lone-noise-std, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "hyper-parameter noise_std for lone-noise-std on noisy-cartpole-v0 needs a noise_type beside it (normal or ornstein-uhlenbeck)"
  why: an action-noise scale without its kind (rl-baselines3-zoo's noise_std without noise_type)
- args: [evaluate, --plugin, gauss-noise, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "unknown noise_type 'gauss' for gauss-noise on noisy-cartpole-v0: did you mean"
  why: an unknown kind of action noise
- args: [evaluate, --plugin, bad-activation, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "unknown activation_fn 'relu6' for bad-activation on noisy-cartpole-v0: did you mean 'relu'?"
  why: an unknown activation function in policy_kwargs
- args: [evaluate, --plugin, lqr, --task, leaky-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "protocol 'leaky' of leaky-cartpole-v0 claims disjoint contexts, but 1 evaluation context(s) are training contexts"
  why: a protocol whose evaluation contexts overlap its training contexts
- args: [runs, --store, "mysql://root@localhost/runs"]
  error: "unknown store URL scheme 'mysql' in 'mysql://root@localhost/runs': use a file path, sqlite:///PATH or postgresql://USER@HOST/DB"
  why: a store URL with an unknown scheme
- args: [runs, --store, "postgresql://nobody:secret@127.0.0.1:1/runs"]
  error: "cannot open results store postgresql://nobody:***@127.0.0.1:1/runs"
  why: a PostgreSQL store whose server is not there (the password is not shown)
- args: [runs, --store, "{legacy}"]
  error: "has schema revision 0001, this benchsuite needs 0002: run `benchsuite store upgrade --store"
  why: a store written before its schema changed
- args: [store, downgrade, --store, "{store}"]
  error: "argument action: invalid choice: 'downgrade'"
  why: an unknown store action
- args: [export, --store, "{store}", --out, /proc/benchsuite-out]
  error: "cannot write /proc/benchsuite-out: No such file or directory; choose a writable --out"
  why: a results folder that cannot be written
- args: [leaderboard, --out, /proc/benchsuite-out]
  error: "cannot write /proc/benchsuite-out"
  why: a leaderboard folder that cannot be written
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --memory-limit, "0", --store, "{store}"]
  error: "--memory-limit must be positive MB, a finite number (got 0)"
  why: a zero memory limit
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --address, "127.0.0.1:6379", --store, "{store}"]
  error: "--address and --retries are for --executor ray; add it, or drop them"
  why: a Ray option without the Ray executor
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --executor, ray, --address, "127.0.0.1:1", --store, "{store}"]
  error: "no Ray cluster at '127.0.0.1:1'"
  why: a Ray cluster address nobody listens at
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --executor, dask, --store, "{store}"]
  error: "argument --executor: invalid choice: 'dask'"
  why: an unknown executor
- args: [evaluate, --plugin, lqr, --task, zero-budget-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "budget 'smoke': steps must be positive (got 0)"
  error: "unknown task 'zero-budget-v0'"
  why: a task whose budget trains for zero steps
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --timeout, nan, --store, "{store}"]
  error: "--timeout must be positive seconds, a finite number (got nan)"
  why: a timeout that is not a number (it would disable the timeout)
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --memory-limit, inf, --store, "{store}"]
  error: "--memory-limit must be positive MB, a finite number (got inf)"
  why: an infinite memory limit
- args: [evaluate, --plugin, sac, --task, noisy-cartpole-v0, --budget, smoke, --checkpoint-every, inf, --store, "{store}"]
  error: "--checkpoint-every must be positive minutes, a finite number (got inf)"
  why: checkpoints every infinity minutes
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --seed, "18446744073709551616", --store, "{store}"]
  error: "--seed takes integers from 0 to 2**32 - 1 (got 18446744073709551616)"
  why: a seed beyond numpy's seeds (it used to fail after the cell had run)
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --seeds, "100000000", --dry-run, --store, "{store}"]
  error: "--seeds must be at least 1 and at most 10,000 (got 100000000)"
  why: a plan too large to hold in memory
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --workers, "100000", --store, "{store}"]
  error: "--workers must be at least 1 and at most 256 (got 100000)"
  why: more workers than any machine runs
- args: [runs]
  env: {BENCHSUITE_STORE: "sqlite:///"}
  error: "store URL 'sqlite:///' names no database file"
  why: a store URL without a database
- args: [runs, --store, "{store}"]
  env: {BENCHSUITE_STORE_TIMEOUT: abc}
  error: "BENCHSUITE_STORE_TIMEOUT='abc' must be seconds"
  why: a store lock timeout that is not a number
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {BENCHSUITE_START_METHOD: bogus}
  error: "unknown start method ($BENCHSUITE_START_METHOD) 'bogus'"
  why: an unknown process start method
- args: [evaluate, --plugin, lqr, --task, escape-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "protocol name '../../escape' is not a plain name"
  error: "unknown task 'escape-v0'"
  why: a task plugin whose protocol name is a path (checked at registration; the plugin is disabled)
- args: [evaluate, --plugin, "lqr\x1b[2J", --task, noisy-cartpole-v0, --store, "{store}"]
  error: "unknown algorithm 'lqr\\x1b[2J'"
  why: a terminal escape sequence in an id (shown, not acted on)
- args: [leaderboard, --results, "{tmp}/[/x]", --out, "{tmp}/[/y]"]
  error: "[/x] does not exist; pass --results DIR"
  why: rich markup in a path (printed as text, never parsed)
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --timeout, inf, --store, "{store}"]
  error: "--timeout must be positive seconds, a finite number (got inf)"
  why: an infinite timeout (it would disable the timeout)
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --timeout, abc, --store, "{store}"]
  error: "argument --timeout: invalid float value: 'abc'"
  why: a timeout that is not a number
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --memory-limit, nan, --store, "{store}"]
  error: "--memory-limit must be positive MB, a finite number (got nan)"
  why: a memory limit that is not a number
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --memory-limit, "-1", --store, "{store}"]
  error: "--memory-limit must be positive MB, a finite number (got -1)"
  why: a negative memory limit
- args: [evaluate, --plugin, sac, --task, noisy-cartpole-v0, --budget, smoke, --checkpoint-every, nan, --store, "{store}"]
  error: "--checkpoint-every must be positive minutes, a finite number (got nan)"
  why: checkpoints every NaN minutes
- args: [evaluate, --plugin, sac, --task, noisy-cartpole-v0, --budget, smoke, --checkpoint-every, "-1", --store, "{store}"]
  error: "--checkpoint-every must be positive minutes, a finite number (got -1)"
  why: checkpoints every negative minutes
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --seed, "4294967296", --store, "{store}"]
  error: "--seed takes integers from 0 to 2**32 - 1 (got 4294967296)"
  why: a seed of 2**32, one past numpy's last
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --seeds, "10001", --dry-run, --store, "{store}"]
  error: "--seeds must be at least 1 and at most 10,000 (got 10001)"
  why: one seed more than a plan may hold
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --executor, ray, --workers, "257", --store, "{store}"]
  error: "--workers must be at least 1 and at most 256 (got 257)"
  why: more Ray workers than the cap
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --executor, ray, --retries, "-1", --store, "{store}"]
  error: "--retries must be at least 0 (got -1)"
  why: negative Ray retries
- args: [evaluate, --plugin, ",", --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  error: "--algorithm ',' names nothing: pass one or more names, comma-separated"
  why: an algorithm list of commas only (it used to say only that nothing was compatible)
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --protocol, ",", --budget, smoke, --store, "{store}"]
  error: "--protocol ',' names nothing"
  why: a protocol list of commas only (it used to run every protocol)
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, "", --store, "{store}"]
  error: "--budget '' names no budget: pass one, or leave --budget out for the task's default"
  why: an empty budget name (it used to run the default budget)
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --dry-run, --store, "{store}"]
  env: {BENCHSUITE_START_METHOD: bogus}
  error: "unknown start method ($BENCHSUITE_START_METHOD) 'bogus'"
  why: an unknown start method with --dry-run (checked before planning, not only when cells run)
- args: [runs, --store, "{store}"]
  env: {BENCHSUITE_STORE_TIMEOUT: nan}
  error: "BENCHSUITE_STORE_TIMEOUT='nan' must be seconds, a finite number >= 0"
  why: a store lock timeout that is NaN
- args: [runs, --store, "{store}"]
  env: {BENCHSUITE_STORE_TIMEOUT: "-1"}
  error: "BENCHSUITE_STORE_TIMEOUT='-1' must be seconds, a finite number >= 0"
  why: a negative store lock timeout
- args: [runs]
  env: {BENCHSUITE_STORE: "sqlite://"}
  error: "store URL 'sqlite://' names no database file: use sqlite:///PATH or a file path"
  why: a store URL of two slashes and no database (it gave a traceback)
- args: [runs]
  env: {BENCHSUITE_STORE: "postgresql://"}
  error: "store URL 'postgresql://' names no database: use postgresql://USER@HOST/DB"
  why: a PostgreSQL store URL without a database (it gave a traceback)
- args: [runs]
  env: {BENCHSUITE_STORE: "{tmp}"}
  error: "unable to open database file; check the path or the server, or pass --store to use another"
  why: a store that is a folder
- args: [runs, --store, "postgresql://nobody@127.0.0.1:notaport/runs"]
  error: "malformed store URL 'postgresql://nobody@127.0.0.1:notaport/runs'"
  why: a store URL whose port is not a number (it gave a traceback)
- args: [runs, --store, ""]
  error: "the store location is empty: pass --store PATH (an SQLite file) or a URL"
  why: an empty --store (it used to open the default store)
- args: [runs, --store, ":memory:"]
  error: "an in-memory store (':memory:') keeps nothing"
  why: an in-memory store, which would record nothing
- args: [store, upgrade, --store, "{bad_json}"]
  error: "file is not a database; the file is corrupt or truncated"
  why: upgrading a results file as if it were a store
- args: [import, "{hostile}/nan.jsonl", --store, "{store}"]
  error: "nan.jsonl:1: invalid run record at metrics.return: Input should be a finite number"
  why: an imported NaN score
- args: [import, "{hostile}/infinity.jsonl", --store, "{store}"]
  error: "infinity.jsonl:1: invalid run record at metrics.return: Input should be a finite number"
  why: an imported infinite score
- args: [import, "{hostile}/no-primary.jsonl", --store, "{store}"]
  error: "is ok but has no 'return' metric, which noisy-cartpole-v0's rows show"
  why: an ok record without its task's primary metric (it was accepted, and crashed the leaderboard)
- args: [import, "{hostile}/key-seed.jsonl", --store, "{store}"]
  error: "disagrees with its fields, which give 'noisy-cartpole-v0/noisy/lqr/smoke/62e79de5/seed8'; the record was edited"
  why: a record whose key names another seed than its field (one seed would count twice)
- args: [import, "{hostile}/key-algorithm.jsonl", --store, "{store}"]
  error: "disagrees with its fields"
  why: a record whose key names another algorithm than its field
- args: [import, "{hostile}/duplicate-key.jsonl", --store, "{store}"]
  error: "duplicate-key.jsonl:1: not a run record: the key 'seed' appears twice in one object"
  why: a JSON object with a key twice (parsers disagree on which counts)
- args: [import, "{hostile}/duplicate-metric.jsonl", --store, "{store}"]
  error: "the key 'return' appears twice in one object"
  why: a score given twice inside metrics
- args: [import, "{hostile}/latin1.jsonl", --store, "{store}"]
  error: "latin1.jsonl:1: not UTF-8 text (byte 0xe9 at column"
  why: a results file that is not UTF-8 (it gave a traceback)
- args: [import, "{store}", --store, "{store}"]
  error: "not UTF-8 text"
  why: importing the SQLite store itself instead of an exported file (it gave a traceback)
- args: [import, "{hostile}/deep.jsonl", --store, "{store}"]
  error: "deep.jsonl:1: not a run record: nested more than 64 levels deep"
  why: a line nested 100,000 deep (it gave a traceback)
- args: [import, "{hostile}/deep-hyperparameters.jsonl", --store, "{store}"]
  error: "nested more than 64 levels deep"
  why: hyper-parameters nested 100 deep, under a fingerprint that matches them
- args: [import, "{hostile}/oversized.jsonl", --store, "{store}"]
  error: "oversized.jsonl:1: a line of over 32 MB, too long for a run record"
  why: a 33 MB line (read in bounded pieces, never whole)
- args: [import, "{hostile}/digits.jsonl", --store, "{store}"]
  error: "digits.jsonl:1: not a run record: a number of thousands of digits"
  why: an integer of 5,000 digits (it gave a traceback)
- args: [import, "{hostile}/path-task.jsonl", --store, "{store}"]
  error: "invalid run record at task: String should match pattern"
  why: a task name that is a path (results/<task>.jsonl would escape its folder)
- args: [import, "{hostile}/path-media.jsonl", --store, "{store}"]
  error: "invalid run record at media.rollout: String should match pattern"
  why: a rollout picture named by a path
- args: [import, "{hostile}/mathtext.jsonl", --store, "{store}"]
  error: "invalid run record at protocol: String should match pattern"
  why: a protocol name with matplotlib mathtext ($\macro$)
- args: [import, "{hostile}/bom.jsonl", --store, "{store}"]
  error: "bom.jsonl:1: not JSON (Unexpected UTF-8 BOM"
  why: a results file saved with a byte-order mark
- args: [import, "{hostile}/list.jsonl", --store, "{store}"]
  error: "invalid run record at (root): Input should be a valid dictionary"
  why: a line that is a JSON list, not a record
- args: [import, "{hostile}/newer-schema.jsonl", --store, "{store}"]
  error: "invalid run record at schema_version: Input should be 1"
  why: a record of a schema this benchsuite does not know
- args: [import, "{hostile}/extra-field.jsonl", --store, "{store}"]
  error: "invalid run record at score_override: Extra inputs are not permitted"
  why: a record with a field the schema does not have
- args: [import, "{hostile}/nan-episode.jsonl", --store, "{store}"]
  error: "invalid run record at episodes.0.ret: Input should be a finite number"
  why: a NaN episode return
- args: [import, "{tmp}", --store, "{store}"]
  error: "Is a directory; pass the path of a *.jsonl file"
  why: importing a folder
- args: [leaderboard, --results, "{hostile}/nan", --out, "{tmp}/board"]
  error: "noisy-cartpole-v0.jsonl:1: invalid run record at metrics.return: Input should be a finite number"
  why: the leaderboard from a results file with a NaN score
- args: [leaderboard, --results, "{hostile}/no-primary", --out, "{tmp}/board"]
  error: "is ok but has no 'return' metric"
  why: the leaderboard from a record without its primary metric (it gave a traceback)
- args: [leaderboard, --results, "{hostile}/latin1", --out, "{tmp}/board"]
  error: "not UTF-8 text (byte 0xe9"
  why: the leaderboard from a results file that is not UTF-8 (it gave a traceback)
- args: [leaderboard, --results, "{hostile}/duplicate-key", --out, "{tmp}/board"]
  error: "the key 'seed' appears twice in one object"
  why: the leaderboard from a record with a duplicate key (it was accepted)
- args: [leaderboard, --results, "{hostile}/path-budget", --out, "{tmp}/board"]
  error: "invalid run record at budget: String should match pattern"
  why: a budget name that is a path (plots/<task>-<budget>-... would escape --out)
- args: [leaderboard, --results, "{hostile}/deep", --out, "{tmp}/board"]
  error: "nested more than 64 levels deep"
  why: the leaderboard from a line nested 100,000 deep (it gave a traceback)
- args: [leaderboard, --results, "{tmp}/edited", --store, "{hostile}/nan.sqlite", --out, "{tmp}/board"]
  error: "nan.sqlite: run 'noisy-cartpole-v0/noisy/lqr/smoke/62e79de5/seed0': invalid run record at metrics.return"
  why: a store whose record was written with a NaN score past the store's checks (it gave a traceback)
- args: [leaderboard, --results, "{tmp}/edited", --store, "{hostile}/not-json.sqlite", --out, "{tmp}/board"]
  error: "not JSON (Expecting property name enclosed in double quotes); the store holds a record benchsuite did not write"
  why: a store whose record is not JSON (it gave a traceback)
- args: [leaderboard, --task, "../../x", --out, "{tmp}/board"]
  error: "unknown task '../../x'"
  why: a leaderboard of a task named by a path
- args: [leaderboard, --task, ",", --out, "{tmp}/board"]
  error: "--task ',' names nothing"
  why: a leaderboard of no task (it used to write an empty leaderboard)
- args: [export, --task, cheetah-v9, --store, "{store}", --out, "{tmp}/out"]
  error: "unknown task 'cheetah-v9': did you mean 'cheetah-v0'?"
  why: exporting an unknown task (it used to say only that nothing was exported)
- args: [export, --store, "{hostile}/path-task.sqlite", --out, "{tmp}/out"]
  error: "invalid run record at task: String should match pattern"
  why: exporting a store whose task is a path (it wrote ../../x.jsonl outside --out)
- args: [export, --store, "{store}", --out, "{hostile}/latin1"]
  error: "latin1/noisy-cartpole-v0.jsonl:1: not UTF-8 text"
  why: exporting into a folder whose results file is not UTF-8 (it gave a traceback; the file is kept)
- args: [runs, --task, noisy-cartpol-v0, --store, "{store}"]
  error: "unknown task 'noisy-cartpol-v0': did you mean 'noisy-cartpole-v0'?"
  why: listing runs of an unknown task (it used to list none)
- args: [runs, --algorithm, lqrr, --store, "{store}"]
  error: "unknown algorithm 'lqrr': did you mean 'lqr'?"
  why: listing runs of an unknown algorithm (it used to list none)
- args: [runs, --budget, smok, --store, "{store}"]
  error: "unknown budget 'smok': did you mean 'smoke'?"
  why: listing runs of an unknown budget (it used to list none)
- args: [runs, --store, "{hostile}/not-json.sqlite"]
  error: "not-json.sqlite: run 'noisy-cartpole-v0/noisy/lqr/smoke/62e79de5/seed0': not JSON"
  why: listing a store whose record is not JSON (it gave a traceback)
- args: [compare, lqr, lqr, --task, noisy-cartpole-v0]
  error: "compare needs two different algorithms (got 'lqr' twice)"
  why: comparing an algorithm with itself
- args: [compare, lqr, random, --task, noisy-cartpole-v0, --budget, smok]
  error: "unknown budget 'smok' for noisy-cartpole-v0: did you mean 'smoke'?"
  why: comparing at an unknown budget (it used to say lqr had no runs)
- args: [compare, lqr, random, --task, noisy-cartpole-v0, --interface, dirct]
  error: "unknown interface 'dirct' for noisy-cartpole-v0: did you mean 'direct'?"
  why: comparing through an unknown interface
- args: [new-plugin, lqr, --dir, "{tmp}"]
  error: "algorithm id 'lqr' is taken by plugin 'baselines'; choose another name"
  why: scaffolding a plugin whose id is taken (installed, it would be disabled)
- args: [new-plugin, my-algo, --dir, /proc/benchsuite-dir]
  error: "cannot write /proc/benchsuite-dir: No such file or directory; choose a writable --dir"
  why: scaffolding into a folder that cannot be written
- args: [evaluate, --plugin, billion-laughs, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "hyper-parameter file 'bad_plugins:laughs.yml' expands to more than 100,000 values"
  why: a hyper-parameter file of nested aliases, a "billion laughs" (it grew the parent to 3.6 GB)
- args: [evaluate, --plugin, recursive-alias, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "hyper-parameter file 'bad_plugins:recursive.yml' expands to more than 100,000 values or 32 levels"
  why: a hyper-parameter file with a recursive alias
- args: [evaluate, --plugin, deep-yaml, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "hyper-parameter file 'bad_plugins:deep.yml' expands to more than 100,000 values or 32 levels"
  why: a hyper-parameter file nested 40 deep
- args: [evaluate, --plugin, python-tag, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "hyper-parameter file 'bad_plugins:python_tag.yml' is not valid YAML: could not determine a constructor"
  why: a hyper-parameter file with a Python object tag (never constructed)
- args: [evaluate, --plugin, int-key, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "hyper-parameter name 1 for int-key on noisy-cartpole-v0 is not a string: quote it in the YAML"
  why: a hyper-parameter named by a number (it gave a traceback)
- args: [evaluate, --plugin, nan-rate, --task, noisy-cartpole-v0, --budget, smoke, --dry-run, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "hyper-parameter learning_rate for nan-rate on noisy-cartpole-v0 holds a NaN or infinite number"
  why: a NaN learning rate (it was planned, and run)
- args: [evaluate, --plugin, missing-yaml, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  error: "hyper-parameter file 'bad_plugins:missing.yml' not found"
  why: a hyper-parameter file the plugin does not ship
- args: [evaluate, --plugin, "Bad Algo", --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "algorithm id 'Bad Algo': use lower-case letters, digits, '-' or '_'"
  error: "unknown algorithm 'Bad Algo'"
  why: a plugin registering an algorithm id that is not a plain id
- args: [evaluate, --plugin, agent-algo, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "implements unknown hook 'benchsuite_register_agents'"
  error: "unknown algorithm 'agent-algo'"
  why: a plugin implementing a hook benchsuite does not have
- args: [evaluate, --plugin, dict-algo, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "benchsuite_register_algorithms registered a dict; it takes a AlgorithmSpec"
  error: "unknown algorithm 'dict-algo'"
  why: a plugin registering a dict instead of an AlgorithmSpec
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --store, "{store}"]
  env: {BENCHSUITE_LOAD_PLUGINS: "nosuch"}
  error: "disabled plugin(s), see the warnings above: nosuch"
  warning: "$BENCHSUITE_LOAD_PLUGINS names it, but no installed plugin or distribution has that name"
  why: BENCHSUITE_LOAD_PLUGINS naming no installed plugin
- args: [evaluate, --plugin, random, --task, split-name-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "unknown train distribution 'training' for protocol 'p': did you mean 'train'? available: default, test, train"
  error: "unknown task 'split-name-v0'"
  why: a task plugin whose protocol trains on an unknown split (train="training"; the plugin is disabled as it registers)
- args: [evaluate, --plugin, random, --task, metric-name-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "unknown metric 'retrun' for task 'metric-name-v0': did you mean 'return'?"
  error: "unknown task 'metric-name-v0'"
  why: a task plugin naming a metric no plugin registers (its primary or shown metrics; the plugin is disabled once all plugins have loaded)
- args: [evaluate, --plugin, random, --task, entry-module-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "task 'entry-module-v0': entry_point 'benchsuite_tasks.cartpole.envs:make' does not resolve"
  error: "unknown task 'entry-module-v0'"
  why: a task plugin whose entry point names a module that does not exist (found by the registration process without importing it; the plugin is disabled)
- args: [evaluate, --plugin, random, --task, entry-attribute-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "task 'entry-attribute-v0': entry_point 'benchsuite_tasks.cartpole.env:mkae' does not resolve"
  error: "unknown task 'entry-attribute-v0'"
  why: a task plugin whose entry point names a function its module does not define (read from the module's source, which is not run; the plugin is disabled)
- args: [evaluate, --plugin, expert, --task, capability-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "task 'capability-v0': capability 'expert' 'benchsuite_tasks.cartpole.env:expret' does not resolve"
  error: "unknown task 'capability-v0'"
  why: a task plugin whose capability (an expert, a linear model) names a function that does not exist (the plugin is disabled)
- args: [evaluate, --plugin, random, --task, overlap-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "task 'overlap-v0': protocol 'held-out' claims disjoint contexts, but its train and test ranges overlap"
  error: "unknown task 'overlap-v0'"
  why: a task plugin whose train-to-test protocol claims disjoint contexts over overlapping train and test ranges (the plugin is disabled)
- args: [evaluate, --plugin, random, --task, no-default-budget-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "unknown budget 'default' for task 'no-default-budget-v0' (its default_budget): did you mean 'smoke'?"
  error: "unknown task 'no-default-budget-v0'"
  why: a task plugin whose default budget is none of its budgets (the plugin is disabled)
- args: [evaluate, --plugin, random, --task, reference-dict-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "task 'reference-dict-v0': references must be Reference objects (got 'low')"
  error: "unknown task 'reference-dict-v0'"
  why: a task plugin whose references name algorithms (the old form), not fixed scores with their sources (the plugin is disabled)
- args: [evaluate, --plugin, random, --task, reference-protocol-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "unknown protocol 'q' for task 'reference-protocol-v0' (reference 'random'): did you mean 'p'?"
  error: "unknown task 'reference-protocol-v0'"
  why: a task plugin whose normalization reference names a protocol it does not have (the plugin is disabled)
- args: [evaluate, --plugin, random, --task, claim-why-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "unknown card heading 'Why our differs' for task 'claim-why-v0' (a claim's why): did you mean 'Why ours differs'?"
  error: "unknown task 'claim-why-v0'"
  why: a task plugin whose claim points its explanation at a heading its card does not have (the plugin is disabled)
- args: [evaluate, --plugin, random, --task, claim-measure-v0, --store, "{store}"]
  env: {PYTHONPATH: "{bad_plugins}"}
  warning: "claim 'a is smoother than b': kind must be better, tie or ratio, measure one of score, steps, roughness, spread"
  error: "unknown task 'claim-measure-v0'"
  why: a task plugin whose claim compares a measure the report does not know (the plugin is disabled)
- args: [evaluate, --plugin, ppo, --task, obstacle-course-humanoid-v1, --table, lr-5e-4, --budget, smoke, --store, "{store}"]
  error: "did you mean 'lr-5e-5'?"
  why: an unknown named hyper-parameter table
- args: [reproduce, --source, "04"]
  error: "unknown source '04' for the reproduction report: did you mean '003'?"
  why: a reproduction report of a source no task reports
- args: [new-plugin, my-algo, --task, my-pendulum, --dir, "{tmp}"]
  error: "new-plugin scaffolds an algorithm (`new-plugin NAME`) or a task (`new-plugin --task NAME`): give one of them"
  why: scaffolding an algorithm and a task at once
- args: [new-plugin, --task, noisy-cartpole, --dir, "{tmp}"]
  error: "task id 'noisy-cartpole-v0' is taken by plugin 'tasks'; choose another name"
  why: scaffolding a task plugin whose task id is taken (installed, it would be disabled)
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --eval-secret, "{tmp}/secret.txt", --store, "{store}"]
  error: "no such file; it takes a file holding the secret, not the secret itself"
  why: --eval-secret given the secret instead of a file that holds it (a command line is visible to every process)
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --store, "{store}"]
  env: {BENCHSUITE_EVAL_SECRET: hunter2}
  error: "the evaluation secret has 7 characters; it needs at least 16"
  why: a secret short enough to guess from its hash in the records
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --eval-secret, "{bad_json}", --store, "{store}"]
  env: {BENCHSUITE_EVAL_SECRET: a-secret-of-enough-length}
  error: "an evaluation secret came from both --eval-secret and $BENCHSUITE_EVAL_SECRET; give it once"
  why: two secrets for one sweep
- args: [evaluate, --plugin, lqr, --task, noisy-cartpole-v0, --budget, smoke, --executor, ray, --store, "{store}"]
  env: {BENCHSUITE_EVAL_SECRET: a-secret-of-enough-length}
  error: "a private evaluation split (--eval-secret) runs with --executor local only"
  why: Ray's workers would need the secret
- args: [leaderboard, --store, "{tmp}/missing.sqlite", --out, "{tmp}/out"]
  error: "no results store at"
  why: a store to read that does not exist (it is not created empty)
- args: [compare, lqr, random, --task, noisy-cartpole-v0, --store, "{tmp}/missing.sqlite"]
  error: "no results store at"
  why: compare reading a store that does not exist
- args: [runs, --store, "{tmp}/missing.sqlite"]
  error: "no results store at"
  why: listing a store that does not exist
- args: [export, --store, "{tmp}/missing.sqlite", --out, "{tmp}/out"]
  error: "no results store at"
  why: exporting a store that does not exist
- args: [rescore, --protocol, noisless, --store, "{store}"]
  error: "unknown protocol 'noisless'"
  why: rescoring onto a protocol the runs' task does not have
- args: [rescore, --protocol, noiseless, --store, "{store}"]
  error: "nothing to rescore: no successful run with a stored policy matches"
  why: rescoring a store whose runs stored no policy
- args: [rescore, --protocol, noiseless, --task, noisy-cartpol, --store, "{store}"]
  error: "unknown task 'noisy-cartpol'"
  why: rescoring the runs of a task that does not exist
