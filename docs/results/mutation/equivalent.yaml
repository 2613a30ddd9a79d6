# Mutants that no test can kill because they do not change what the code computes (make mutation,
# experiments/mutation_report.py). Key: '<module>.<function>: <the mutated line>'; value: why.
"wsr_ppo.analysis.evaluation.force_policy: return np.clip(a[:, 0].numpy().astype(None), -1.0, 1.0)": "astype(None) is astype(float64), numpy's default dtype"
"wsr_ppo.analysis.evaluation.summarize: \"recovery_time_s\": float(np.mean(t_rec[ok])) if ok.any() else float(\"NAN\"),": "float('NAN') is the same nan as float('nan')"
"wsr_ppo.analysis.evaluation.evaluate: det = run(params, force_policy(actor, params, ), episodes, seed=seed)": "deterministic=True is force_policy's default"
"wsr_ppo.analysis.evaluation.evaluate: sto = run(params, force_policy(actor, params, None, gen), episodes, seed=seed)": "None is falsy like False: the stochastic policy either way"
"wsr_ppo.analysis.evaluation.episode_metrics: t = np.arange(1, T + 2) * dt": "t is only indexed at 0..T-1; the extra last element is never read"
"wsr_ppo.analysis.evaluation.episode_metrics: dF = np.abs(np.diff(force, axis=0)) if T > 1 else np.zeros((2, n))": "one-step episodes: the sum and the max of zeros are 0 for any number of zero rows"
"wsr_ppo.algos.ppo.start_update: logp = dist.log_prob(batch.actions[idx]).sum(+1)": "the minibatch log-probs are (n, act_dim): dim 1 is dim -1"
"wsr_ppo.algos.ppo.start_update: entropy = dist.entropy().sum(+1).mean()": "the minibatch entropies are (n, act_dim): dim 1 is dim -1"
"wsr_ppo.algos.ppo.start_update: actor_loss = pg_loss - s.ent_coef * entropy if (s.ent_coef) or True else pg_loss": "with ent_coef = 0 the bonus 0 * H adds nothing to the loss or its gradient"
"envs.hydraulics.HydraulicZOH.build: a1 = 1.0 / np.asarray(tau_v, dtype=None)              # spool pole [1/s]": "tau_v is a float or a float array: asarray keeps float64"
"envs.hydraulics.HydraulicZOH.build: a1 = 1.0 / np.asarray(tau_v, )              # spool pole [1/s]": "tau_v is a float or a float array: asarray keeps float64"
"envs.hydraulics.HydraulicZOH.build: close = np.abs(da) <= 1e-9 * np.maximum(a1, a2)": "differs only when |a2 - a1| equals 1e-9 max(a1, a2) exactly, where both branches agree with the matrix exponential to 1e-7"
"envs.hydraulics.HydraulicZOH.build: close = np.abs(da) < 1e-9 / np.maximum(a1, a2)": "moves the double-pole threshold; on either side both branches agree with the matrix exponential to < 1e-5 relative (measured with poles 1e-10, 1e-11, 1e-12 apart)"
"envs.hydraulics.HydraulicZOH.build: safe = np.where(close, 2.0, da)": "safe is read only where close is false; 1.0 there is just a non-zero placeholder"
"envs.reward.base_penalty: over = p.k_overshoot * np.maximum(0.0, -x_pen) if (p.k_overshoot) or True else 0.0": "with k_overshoot = 0 the term is 0 * max(...) = 0, the same as 0.0"
? 'envs.sensors.Sensors.__init__: self.noise = np.zeros((n, max_steps + 1, 2)) if (self.x_noise or self.v_noise) or True else None'
: with both noise sigmas 0 the reading adds 0 x n (+-0.0), which leaves x and v bitwise unchanged
'envs.sensors.Sensors.__init__: self.noise = np.zeros((n, max_steps + 2, 2)) if (self.x_noise or self.v_noise) else None': the extra sample would be read only past max_steps, which an episode never reaches (it is truncated there)
'envs.sensors.Sensors.read: k = np.minimum(k, self.noise.shape[1] + 1)  # past max_steps the last sample is held': 'k <= max_steps = shape[1] - 1 inside an episode: the clamp never binds either way'
? 'wsr_ppo.algos.lagrange.Lagrange.update: self._lam.clamp_(0.0, self.lambda_max if (self.lambda_max is not None) or True else float("inf"))'
: 'lambda_max None: clamp_(0, None) clamps at 0 only, the same as an upper bound of inf'
? 'wsr_ppo.algos.lagrange.Lagrange.update: self._lam.clamp_(0.0, self.lambda_max if self.lambda_max is not None else float("INF"))'
: float('INF') is the same inf as float('inf')
'wsr_ppo.run.bookkeeping.batch_charts: "charts/recovery_time": float(rec.mean()) if (rec.size) or True else math.nan,': the mean of no recovery times is nan (with numpy's warning), the same nan
'wsr_ppo.algos.critic_process._fit: opt = opt_class(net.parameters(), )': "load_state_dict then restores every param-group setting (lr, eps, betas, fused) from the trainer's optimiser"
'wsr_ppo.algos.critic_process._serve: return': 'the loop is the last statement of the function: return and break both end it'
'wsr_ppo.algos.critic_process._serve: body = pickle.dumps(answer, protocol=None)': "pickle.loads reads any protocol: the default one (4 or 5) carries the same objects"
'wsr_ppo.algos.critic_process._serve: body = pickle.dumps(answer, )': "pickle.loads reads any protocol: the default one (4 or 5) carries the same objects"
'wsr_ppo.run.export.DeployedGymPolicy.__init__: self.clip = float(obs_norm.clip) if on else float("INF")': "float('INF') is the same inf as float('inf')"
'wsr_ppo.rollout.fixed_steps.StepCollector.__init__: self._obs = ""  # normalised observation the next step starts from': "a collect before reset fails either way: writing None or '' into the float32 buffer raises"
'wsr_ppo.rollout.fixed_steps.StepCollector.__init__: self._len = np.zeros(self.n, dtype=None)': 'the lengths are read only through int(): float64 counts are exact below 2^53'
'wsr_ppo.rollout.fixed_steps.StepCollector.__init__: self._len = np.zeros(self.n, )': 'the lengths are read only through int(): float64 counts are exact below 2^53'
'wsr_ppo.rollout.normalization.RunningMeanStd.__init__: self.mean = np.zeros(shape, None)': "float64 is numpy's default dtype"
'wsr_ppo.rollout.normalization.RunningMeanStd.__init__: self.mean = np.zeros(shape, )': "float64 is numpy's default dtype"
'wsr_ppo.rollout.normalization.RunningMeanStd.__init__: self.var = np.ones(shape, None)': "float64 is numpy's default dtype"
'wsr_ppo.rollout.normalization.RunningMeanStd.__init__: self.var = np.ones(shape, )': "float64 is numpy's default dtype"
'wsr_ppo.rollout.normalization.RewardNormalizer.__init__: self.returns = np.zeros(num_envs, None)': "float64 is numpy's default dtype"
'wsr_ppo.rollout.normalization.RewardNormalizer.__init__: self.returns = np.zeros(num_envs, )': "float64 is numpy's default dtype"
'wsr_ppo.rollout.gym_env.to_env_action: def to_env_action(u: np.ndarray, low: np.ndarray, high: np.ndarray, action_map: str = "XXaffineXX") -> np.ndarray:': "every action_map other than 'clip' is the affine map"
'wsr_ppo.rollout.gym_env.to_env_action: def to_env_action(u: np.ndarray, low: np.ndarray, high: np.ndarray, action_map: str = "AFFINE") -> np.ndarray:': "every action_map other than 'clip' is the affine map"
'wsr_ppo.rollout.gym_env.make_vector_env: kwargs = None': 'gymnasium.make_vec takes vector_kwargs None as {}'
'wsr_ppo.rollout.gym_env.check_env: return Spaces(obs_dim=int(obs.shape[0]), act_dim=int(act.shape[0]), low=act.low.astype(None), high=act.high.astype(np.float64),': "astype(None) is astype(float64), numpy's default dtype"
'wsr_ppo.rollout.gym_env.check_env: return Spaces(obs_dim=int(obs.shape[0]), act_dim=int(act.shape[0]), low=act.low.astype(np.float64), high=act.high.astype(None),': "astype(None) is astype(float64), numpy's default dtype"
'wsr_ppo.rollout.fixed_steps.StepCollector.collect: raw, r, te, tr, info = self.venv.step(to_env_action(u.astype(None), self.spaces.low, self.spaces.high,': "astype(None) is astype(float64), numpy's default dtype"
'wsr_ppo.rollout.fixed_steps.StepCollector.collect: r = np.asarray(r, None)': "Gymnasium's vector envs return the rewards as a float64 array already (SyncVectorEnv's and AsyncVectorEnv's buffers, the plant's own)"
'wsr_ppo.rollout.fixed_steps.StepCollector.collect: r = np.asarray(r, )': "Gymnasium's vector envs return the rewards as a float64 array already (SyncVectorEnv's and AsyncVectorEnv's buffers, the plant's own)"
'wsr_ppo.rollout.fixed_steps.StepCollector.collect: next_obs[t, done] = self.obs_norm(final, update=None)': 'None is falsy like False: the final observations do not update the statistics either way'
'wsr_ppo.algos.ppo.fit_critics: opt.zero_grad(set_to_none=None)': 'gradients zeroed instead of freed: backward then writes the same values, the step is the same'
'wsr_ppo.algos.ppo.fit_critics: opt.zero_grad(set_to_none=False)': 'gradients zeroed instead of freed: backward then writes the same values, the step is the same'
'wsr_ppo.algos.losses.value_loss: def value_loss(v_pred, v_target, v_old=None, clip: float | None = None, style: str = "XXmaxXX"):': "every style other than 'clipped_prediction' is the max of the two losses"
'wsr_ppo.algos.losses.value_loss: def value_loss(v_pred, v_target, v_old=None, clip: float | None = None, style: str = "MAX"):': "every style other than 'clipped_prediction' is the max of the two losses"
'wsr_ppo.algos.critic_process.CriticProcess.submit: job = pickle.dumps((payload, obs, s, generator_state, where), protocol=None)': "pickle.loads reads any protocol: the default one (4 or 5) carries the same objects"
'wsr_ppo.algos.critic_process.CriticProcess.submit: job = pickle.dumps((payload, obs, s, generator_state, where), )': "pickle.loads reads any protocol: the default one (4 or 5) carries the same objects"
'wsr_ppo.algos.critic_process.CriticProcess.result: code = self._proc.wait(timeout=5.0) if (self._proc.poll() is None) and False else self._proc.returncode': "the answer is missing because the worker's stdout reached EOF, so it has exited: poll() (still evaluated) reaps it and returncode is its exit code"
'wsr_ppo.algos.critic_process.CriticProcess.result: code = self._proc.wait(timeout=5.0) if (self._proc.poll() is None) or True else self._proc.returncode': "the worker has exited (EOF on its stdout): wait returns its exit code at once"
'wsr_ppo.algos.critic_process.CriticProcess.result: code = self._proc.wait(timeout=None) if self._proc.poll() is None else self._proc.returncode': "the worker has exited (EOF on its stdout): wait returns at once, whatever its timeout"
'wsr_ppo.algos.critic_process.CriticProcess.result: code = self._proc.wait(timeout=6.0) if self._proc.poll() is None else self._proc.returncode': "the worker has exited (EOF on its stdout): wait returns at once, whatever its timeout"
'wsr_ppo.algos.critic_process.CriticProcess.result: code = self._proc.wait(timeout=5.0) if self._proc.poll() is not None else self._proc.returncode': "the worker has exited (EOF on its stdout): poll() reaped it, and wait returns the same exit code at once"
'wsr_ppo.algos.ppo.start_update: opt.zero_grad(set_to_none=None)': 'gradients zeroed instead of freed: backward then writes the same values, the step is the same'
'wsr_ppo.algos.ppo.start_update: opt.zero_grad(set_to_none=False)': 'gradients zeroed instead of freed: backward then writes the same values, the step is the same'
'wsr_ppo.algos.ppo._clip: if s.grad_clip == "joint" and len(groups) >= 1:': 'joint clipping keeps the critics in this process (ppo.critics_apart), so _clip always gets two groups or more there'
'wsr_ppo.algos.critic_process.CriticProcess.result: body = _read(out, _LEN.unpack(size)[0]) if tag in (b"K", b"E") or size else None': "the worker writes only b'K' or b'E' before a length; at EOF the tag is b'' and the size None, so the or is false where the and is"
'wsr_ppo.analysis.evaluation.episode_metrics: docked = box[-1] & entered & (at_rest if (rest_v_tol is not None) or True else True)': 'without rest_v_tol, at_rest is |v| < success_v_tol at the end, which box[-1] already requires'
'wsr_ppo.run.export._save_script: tmp = path.with_suffix(path.suffix + "XX.tmpXX")': "the temporary file's name is never seen: it is written and renamed onto the target"
'wsr_ppo.run.export._save_script: tmp = path.with_suffix(path.suffix + ".TMP")': "the temporary file's name is never seen: it is written and renamed onto the target"
'wsr_ppo.run.export._save_script: warnings.filterwarnings("ignore", message=".*torch.jit")  # everywhere, C++ included': "a broader filter inside catch_warnings: torch.jit.script's DeprecationWarning is the only warning raised there"
'wsr_ppo.run.export._save_script: warnings.filterwarnings("ignore", category=DeprecationWarning, )  # everywhere, C++ included': "a broader filter inside catch_warnings: torch.jit.script's DeprecationWarning is the only warning raised there"
'wsr_ppo.run.export.DeployedPolicy.__init__: self.register_buffer("obs_scale", torch.tensor([params.reward.x_max, params.reward.v_max], dtype=None))': "torch.tensor of Python floats is float32, torch's default dtype"
'wsr_ppo.run.export._save_script: warnings.filterwarnings("ignore", category=DeprecationWarning, message=".*TORCH.JIT")  # everywhere, C++ included': "the warnings module compiles a filter's message regex case-insensitively (re.I)"
'wsr_ppo.run.export.DeployedPolicy.__init__: self.register_buffer("obs_scale", torch.tensor([params.reward.x_max, params.reward.v_max], ))': "torch.tensor of Python floats is float32, torch's default dtype"
"envs.reward.base_penalty: excess = envelope_excess(x, v, p) if (excess is None) or True else excess": "the excess passed in is envelope_excess(x, v, p) of the same x, v, p (computed once per step by the env); recomputing it gives the same array, only a second evaluation's time differs"
"envs.reward.envelope_cost: excess = envelope_excess(x, v, p) if (excess is None) or True else excess": "the excess passed in is envelope_excess(x, v, p) of the same x, v, p (computed once per step by the env); recomputing it gives the same array, only a second evaluation's time differs"
'envs.reward.reward_terms: base = base_penalty(x, v, p, x_stop if p.penalty_position == "stop_point" else x, None) if p.use_base else zero': "base_penalty then recomputes envelope_excess(x, v, p), the array it was handed: the same values, a second evaluation's time"
'envs.reward.reward_terms: base = base_penalty(x, v, p, x_stop if p.penalty_position == "stop_point" else x, ) if p.use_base else zero': "base_penalty then recomputes envelope_excess(x, v, p), the array it was handed: the same values, a second evaluation's time"
"envs.arresting_gear.ArrestingGearVectorEnv._check_finite: if not np.isfinite(self.x.sum() + self.v.sum() - self.P.sum()):": "a nan or an inf in any of x, v, P makes the combination non-finite whatever the signs (inf - inf = nan), and finite states (|P| <= 21 MPa) cannot overflow either way"
"envs.arresting_gear.ArrestingGearVectorEnv._check_finite: if not np.isfinite(self.x.sum() - self.v.sum() + self.P.sum()):": "a nan or an inf in any of x, v, P makes the combination non-finite whatever the signs (inf - inf = nan), and finite states (|P| <= 21 MPa) cannot overflow either way"
"envs.arresting_gear.ArrestingGearVectorEnv.step: excess = None  # read by the k2 penalty and by the cost": "reward_terms and envelope_cost then compute envelope_excess(x, v) themselves: the same values, computed twice"
"envs.arresting_gear.ArrestingGearVectorEnv.step: r_base, r_pbrs, r_final, rew, self._phi = reward.reward_terms(self._phi, x, None, success, terminated, p.reward, x_stop, excess)": "reward_terms reads v only to compute the envelope excess when it is not given; the env gives it"
"envs.arresting_gear.ArrestingGearVectorEnv.step: r_base, r_pbrs, r_final, rew, self._phi = reward.reward_terms(self._phi, x, v, success, terminated, p.reward, x_stop, None)": "reward_terms then computes envelope_excess(x, v) itself: the array it was handed, computed twice"
"envs.arresting_gear.ArrestingGearVectorEnv.step: r_base, r_pbrs, r_final, rew, self._phi = reward.reward_terms(self._phi, x, v, success, terminated, p.reward, x_stop, )": "reward_terms then computes envelope_excess(x, v) itself: the array it was handed, computed twice"
"envs.arresting_gear.ArrestingGearVectorEnv.step: r_base=r_base, r_pbrs=r_pbrs, r_final=r_final, cost=reward.envelope_cost(None, v, p.reward, excess))": "envelope_cost reads x and v only to compute the excess when it is not given; the env gives it"
"envs.arresting_gear.ArrestingGearVectorEnv.step: r_base=r_base, r_pbrs=r_pbrs, r_final=r_final, cost=reward.envelope_cost(x, None, p.reward, excess))": "envelope_cost reads x and v only to compute the excess when it is not given; the env gives it"
"envs.arresting_gear.ArrestingGearVectorEnv.step: r_base=r_base, r_pbrs=r_pbrs, r_final=r_final, cost=reward.envelope_cost(x, v, p.reward, None))": "envelope_cost then computes envelope_excess(x, v) itself: the array it was handed, computed twice"
"envs.arresting_gear.ArrestingGearVectorEnv.step: r_base=r_base, r_pbrs=r_pbrs, r_final=r_final, cost=reward.envelope_cost(x, v, p.reward, ))": "envelope_cost then computes envelope_excess(x, v) itself: the array it was handed, computed twice"
"envs.arresting_gear.ArrestingGearVectorEnv.reset: self._needs_reset = None": "None and False are both falsy: step reads it only as `if self._needs_reset`"
"envs.arresting_gear.ArrestingGearVectorEnv._reset_envs: self._refresh_derived(None)": "x[None] indexes every environment: the constants of those not reset are recomputed from their unchanged values, to the same numbers"
"envs.arresting_gear.ArrestingGearVectorEnv._reset_envs: arr[idx] = np.broadcast_to(np.asarray(state[key], dtype=None), (self.num_envs,))[idx]": "arr is float64: assigning into it casts integers as asarray(dtype=float) would"
"envs.arresting_gear.ArrestingGearVectorEnv._reset_envs: arr[idx] = np.broadcast_to(np.asarray(state[key], ), (self.num_envs,))[idx]": "arr is float64: assigning into it casts integers as asarray(dtype=float) would"
"envs.arresting_gear.ArrestingGearEnv.step: obs, rew, term, trunc, info = self._vec.step(np.asarray(action, dtype=np.float64).reshape(1))": "the batched step reshapes the action to (num_envs,) = (1,) itself"
"envs.arresting_gear.ArrestingGearEnv.step: obs, rew, term, trunc, info = self._vec.step(np.asarray(action, dtype=np.float64).reshape(1, ))": "the batched step reshapes the action to (num_envs,) = (1,) itself"
"envs.arresting_gear.ArrestingGearEnv.step: obs, rew, term, trunc, info = self._vec.step(np.asarray(action, dtype=None).reshape(1, 1))": "the batched step reads the action as float64 itself"
"envs.arresting_gear.ArrestingGearEnv.step: obs, rew, term, trunc, info = self._vec.step(np.asarray(action, ).reshape(1, 1))": "the batched step reads the action as float64 itself"
# The stiction branch's sign tests: these mutants differ from the code only where a product or a
# divisor is exactly 0.0 (a force balance or a speed to the last bit), which no draw or test state
# reaches; not equivalent in exact arithmetic, equivalent on every reachable float state.
"envs.arresting_gear.ArrestingGearVectorEnv._mechanics: reel_in = gr / f_lo < 0.0  # breaking away toward the dock (sign(f_lo) = direction of motion)": "same sign as gr * f_lo unless f_lo is exactly 0.0 N"
"envs.arresting_gear.ArrestingGearVectorEnv._mechanics: reel_in = gr * f_lo <= 0.0  # breaking away toward the dock (sign(f_lo) = direction of motion)": "differs only where gr * f_lo is exactly 0.0 (x = 0 to the bit, or a band edge)"
"envs.arresting_gear.ArrestingGearVectorEnv._mechanics: tau = np.where(moving, vr / np.where(moving, vr - vs, 2.0), 0.0)  # fraction of h to rest": "the inner default only guards the division where the UUV is not moving, where the outer where picks 0 anyway"
# t_hold is read only where the cable sticks, and sticking means f_lo f_hi <= 0, i.e. H0 / 2g lies
# in [lo, hi] already: the clip and the g = 0 guard act only at g = 0 exactly (x = 0.0 m to the bit).
"envs.arresting_gear.ArrestingGearVectorEnv._mechanics: t_hold = np.clip(H0 / np.where(gr == 0.0, np.inf, 2.0 * gr), lo, None)": "where the cable sticks H0 / 2g is in [lo, hi] already; the upper clip never acts"
"envs.arresting_gear.ArrestingGearVectorEnv.__init__: self.single_observation_space = spaces.Box(-np.inf, np.inf, shape=(2,), )": "Box's default dtype is np.float32, the one given"
"envs.arresting_gear.ArrestingGearVectorEnv.__init__: self.single_action_space = spaces.Box(-1.0, 1.0, shape=None, dtype=np.float32)": "a Box with scalar bounds and no shape is of shape (1,), the one given"
"envs.arresting_gear.ArrestingGearVectorEnv.__init__: self.single_action_space = spaces.Box(-1.0, 1.0, dtype=np.float32)": "a Box with scalar bounds and no shape is of shape (1,), the one given"
"envs.arresting_gear.ArrestingGearVectorEnv.__init__: self.single_action_space = spaces.Box(-1.0, 1.0, shape=(1,), )": "Box's default dtype is np.float32, the one given"
"envs.arresting_gear.ArrestingGearVectorEnv.__init__: self._refresh_derived(None)": "indexing with None is a view of the whole array with a new leading axis: every assignment through it writes every environment, as the all-True mask does"
"envs.arresting_gear.ArrestingGearVectorEnv._refresh_derived: self._delta = 1.0 if (np.all(delta == 1.0)) and False else delta  # scalar 1.0: no pow in the hot path": "delta is then kept as the array of ones: x ** 1.0 is x exactly (IEEE pow), only the fast path is lost"
"envs.arresting_gear.ArrestingGearVectorEnv._refresh_derived: self._delta = 1.0 if np.all(None) else delta  # scalar 1.0: no pow in the hot path": "np.all(None) is False: delta is then kept as the array of ones, and x ** 1.0 is x exactly (IEEE pow), only the fast path is lost"
"wsr_ppo.analysis.evaluation.force_policy: a, _ = actor.act(obs, deterministic=None, generator=generator)": "None is falsy: both actors' act test `if deterministic`, so None samples exactly as False does"
"wsr_ppo.analysis.evaluation.force_policy: a, _ = actor.act(obs, generator=generator)": "deterministic defaults to False in both actors' act (Actor, SquashedGaussianActor): the same call"
'wsr_ppo.run.export.DeployedPolicy.__init__: self.history = bool(getattr(actor, "history", None))  # 4 inputs: + mean acceleration [m/s^2], mean command [N]': 'bool(None) is bool(0): an actor without the attribute exports its two-number state either way'
'wsr_ppo.rollout.history.ResponseHistory.reset: self._v = np.repeat(obs[:, 1, None].astype(None), W + 1, axis=1)': "astype(None) is astype(float64), numpy's default dtype"
'wsr_ppo.rollout.history.ResponseHistory.step: self._j = (self._j - 1) % self._a.shape[1]': 'the commands enter only as the mean over the whole ring: the order they are written in changes only the order of its float sum (the last bit)'
'wsr_ppo.run.export.DeployedPolicy.__init__: self.history = bool(getattr(actor, "history", 1))  # 4 inputs: + mean acceleration [m/s^2], mean command [N]': "only an actor without the attribute (SAC's, two inputs) meets the default, and for its two-column state the four-input path is the same: s[:, 2:3] and s[:, 3:4] are empty, so the cat is s / obs_scale"
'wsr_ppo.run.export.DeployedPolicy.__init__: self.pull = self.history and bool(getattr(actor, "history_pull", None))  # 5: + drift estimate [m/s^2]': 'bool(None) is bool(False): an actor without the attribute does not read the pull either way'
'wsr_ppo.analysis.evaluation.force_policy: mass = params.uuv.mass if getattr(actor, "history_pull", None) else None  # the nominal UUV''s, as in training': 'None is falsy like False: an actor without the attribute gets a history without the pull either way'
? 'wsr_ppo.rollout.episodes.Collector.__init__: self._obs = np.zeros((self.T + 2, B, 2 + (history.inputs if history else 0) + (saute is not None)), dtype=np.float32)'
: 'the buffer gets one row more; only obs[: T + 1] is ever written or returned'
? 'wsr_ppo.rollout.episodes.Collector.__init__: self._z = np.zeros((self.T, B)) if (saute is not None) or True else None  # saute: the budget left after each step'
: without saute the budget buffer is allocated and never read (every use is under sb is not None)
'wsr_ppo.analysis.evaluation.force_policy: if getattr(actor, "history", None):': 'None is falsy like 0: an actor without the attribute has no history either way'
? 'wsr_ppo.analysis.evaluation._HistoryPolicy.command: self.last = self.action(self.history.reset(obs) if first else self.history.step(self.last, obs, pull if (self.reads_pull) or True else None))'
: closed_loop.run passes a pull only to a policy whose reads_pull is true; any other is called policy(x, v), so pull is None and None is passed either way
'wsr_ppo.analysis.evaluation._ResidualPolicy.reset: self.actor_reset(None)': the actor's reset is _HistoryPolicy.reset, which ignores n (it only marks the next call as each episode's first)
'wsr_ppo.analysis.evaluation._SautePolicy.__call__: x, v = np.asarray(x, dtype=None), np.asarray(v, dtype=np.float64)': 'closed_loop.run passes the plant''s float64 state: asarray keeps float64 either way'
'wsr_ppo.analysis.evaluation._SautePolicy.__call__: x, v = np.asarray(x, ), np.asarray(v, dtype=np.float64)': 'closed_loop.run passes the plant''s float64 state: asarray keeps float64 either way'
'wsr_ppo.analysis.evaluation._SautePolicy.__call__: x, v = np.asarray(x, dtype=np.float64), np.asarray(v, dtype=None)': 'closed_loop.run passes the plant''s float64 state: asarray keeps float64 either way'
'wsr_ppo.analysis.evaluation._SautePolicy.__call__: x, v = np.asarray(x, dtype=np.float64), np.asarray(v, )': 'closed_loop.run passes the plant''s float64 state: asarray keeps float64 either way'
? 'wsr_ppo.analysis.evaluation._SautePolicy.__init__: self.started = None  # False: the next call is each episode''s first step (the whole budget)'
: 'None is falsy like False: the next call starts the budget either way'
'wsr_ppo.analysis.evaluation._SautePolicy.reset: self.started = None': 'None is falsy like False: the next call starts the budget either way'
