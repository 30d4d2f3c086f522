# Bad input, one case per entry: the command line (after `benchsuite`), a substring of the one-line error
# it must print, and why. Every case must exit 2 and leave the store unchanged. {store} is a store that
# holds one recorded run; {tmp} a fresh folder; {bad_json} / {bad_record} / {bad_yaml} files written by
# the test; {edited} a results folder whose one record's hyper-parameters were edited under its fingerprint. `docs/errors.md` is generated from this file (a test keeps it current).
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
- args: [evaluate, --task, noisy-cartpole-v0]
  error: "the following arguments are required: --plugin/-p"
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
  error: "disabled plugin(s), see the warnings above: bad_budget, bad_duplicate, bad_import, bad_names, bad_signature"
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
