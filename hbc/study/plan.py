"""What the workflow's jobs get from a study config: their files, seeds, settings and params,
and their cluster requests. The rules (workflow/rules/*.smk) only wire these together.

Mappings reach rules as sorted JSON: Snakemake compares params as text, so reordered keys in
a config file rerun nothing, and a changed value reruns exactly the jobs that read it.
"""

from __future__ import annotations

import json
import os
import shlex
from pathlib import Path
from types import SimpleNamespace

from hbc.analysis.push_curve import curve_levels, with_push_curve
from hbc.baselines.dynsyn import DynSynSettings
from hbc.baselines.sac_settings import SacSettings
from hbc.core.config import HbcConfig, effective_config
from hbc.records.manifest import DEFAULT_COMMAND, shard_key
from hbc.records.tables import check_footers
from hbc.study import job_resources as resources
from hbc.study.design import (
    check_study,
    condition_duration,
    condition_settings,
    quiet_conditions,
    reference_condition,
    shard_plan,
    study_condition,
    trial_seed,
)
from hbc.study.registry import LEARNED


def _json(value) -> str:
    return json.dumps(value, sort_keys=True, allow_nan=False)


def run_command(config_files=(), config_overrides=None, cores: int = 2) -> str:
    """The snakemake command that builds this study again: its --configfile and --config
    options, as the run was started with them."""
    parts = ["snakemake", "--cores", str(cores)]
    for path in config_files:
        rel = os.path.relpath(path)
        parts += ["--configfile", rel if not rel.startswith("..") else str(path)]
    pairs = [f"{k}={v if isinstance(v, str) else json.dumps(v)}" for k, v in (config_overrides or {}).items()]
    if pairs:
        parts += ["--config", *pairs]
    return shlex.join(parts)


class StudyPlan:
    def __init__(self, config: dict, config_files=(), sql_dir: str | Path = "workflow/sql",
                 command: str = DEFAULT_COMMAND):
        """Checks everything about the config that would fail only once its jobs run, and
        names any shard whose Parquet footer is damaged (HbcError, one line). command: the
        snakemake command the run was started with (run_command), for the hints."""
        config = with_push_curve(config)  # the push_curve section's conditions, as any other
        self.config = config
        self.profile = check_study(config, config_files)  # the model's raw profile
        self.model_name = self.profile.get("name", config["model"])
        self.shards = {(s["condition"], s["shard"]): s for s in shard_plan(config)}
        self.conditions = list(config["conditions"])
        self.parsed_conditions = {name: study_condition(config, name) for name in config["conditions"]}
        self.analysis = config["analysis"]
        self.quiet = quiet_conditions(config)  # quiet-standing statistics leave pushed conditions out
        self.reference = reference_condition(config)  # the condition others are drawn against
        self.exo = config.get("exoskeleton")  # the hip exoskeleton, its tuning and push test
        self.baselines = config.get("baselines") or {}
        self.sac = SacSettings.from_spec(self.baselines.get("sac"))
        DynSynSettings.from_spec(self.baselines.get("dynsyn"))  # checked before any job
        self.baseline_seeds = [trial_seed(config["base_seed"], "baseline", i)
                               for i in range(self.baselines.get("trials", 0))]
        # quiet conditions with weakened muscles, compared with the reference in the claims
        self.injured = [c for c in self.quiet
                        if c != self.reference and self.parsed_conditions[c].muscle_force_scale]
        self.curve_levels = curve_levels(config["push_curve"]) if config.get("push_curve") else []
        self.sql_dir = Path(sql_dir)
        self.render_picks = self._render_picks()
        check_footers(self.shard_files("trials") + self.shard_files("frames"), f"rm {{path}} && {command}")

    # --- trials -------------------------------------------------------------------------
    def shard_files(self, kind: str, conditions=None) -> list[str]:
        return [f"results/{kind}/condition={c}/shard-{k}.parquet"
                for c, k in self.shards if conditions is None or c in conditions]

    def study_records(self, wildcards=None) -> dict:
        return {"trials": self.shard_files("trials"), "frames": self.shard_files("frames")}

    def muscle_records(self, wildcards=None) -> dict:
        """The trials and the per-trial muscle means (rule muscle_means) of the study."""
        return {"trials": self.shard_files("trials"), "muscles": self.shard_files("muscles")}

    def shard_key(self, wildcards, code: str) -> str:
        """The key of a shard's params (hbc/records/manifest.py): what its files carry and the study
        plan lists, so a shard made by another config or other code reads as stale."""
        return shard_key({"model": self.config["model"], "model_path": self.config.get("model_path"),
                          "duration": self.shard_duration(wildcards), "seeds": self.shard_seeds(wildcards),
                          "condition": self.condition_changes(wildcards),
                          "settings": self.shard_settings(wildcards), "code": code})

    def manifest(self, code: str) -> str:
        """Every shard file of the study (relative to results/) and the metadata it must carry
        (JSON, for the study_plan rule's params)."""
        files = {}
        for condition, shard in self.shards:
            key = self.shard_key(SimpleNamespace(condition=condition, shard=str(shard)), code)
            for kind in ("trials", "frames"):
                files[f"{kind}/condition={condition}/shard-{shard}.parquet"] = {"shard_key": key}
            files[f"muscles/condition={condition}/shard-{shard}.parquet"] = {
                "shard_key": key, "settle_time": self.analysis["settle_time"]}
        return _json(files)

    def shard_seeds(self, wildcards) -> list[int]:
        return self.shards[(wildcards.condition, int(wildcards.shard))]["seeds"]

    def condition_settings(self, condition: str | None) -> dict:
        return condition_settings(self.config, condition)

    def shard_settings(self, wildcards) -> str:
        return _json(self.condition_settings(wildcards.condition))

    def condition_changes(self, wildcards) -> str:
        """What the condition changes in the model and the trial (muscles, pushes, exoskeleton)."""
        spec = self.config["conditions"][wildcards.condition]
        return _json({k: spec[k] for k in ("muscle_force_scale", "push", "exo") if k in spec})

    def exo_gains_input(self, wildcards) -> dict:
        """The tuned gains, for a condition whose exoskeleton is `optimised`."""
        optimised = self.config["conditions"][wildcards.condition].get("exo") == "optimised"
        return {"gains": "results/exo/best_gains.json"} if optimised else {}

    def settings(self) -> str:
        return _json(self.config.get("settings", {}))

    def sac_params(self) -> str:
        return _json(self.baselines.get("sac", {}))

    # --- exoskeleton ----------------------------------------------------------------------
    def exo_tuning_params(self, wildcards=None) -> str:
        t = self.exo["tuning"]
        return _json({
            "device": self.exo.get("device", {}), "bounds": self.exo["bounds"],
            "iterations": t["iterations"], "initial": t["initial"], "seed": t.get("seed", 0),
            "seeds": [trial_seed(self.config["base_seed"], "exo_tuning", i) for i in range(t["trials"])],
            "duration": t["duration"], "push": t.get("push"), "reference": t.get("reference"),
            # candidates per acquisition step; 1 (the default) adds nothing, so a study's tuning
            # and its running history stay as they were
            **({"batch": t["batch"]} if t.get("batch", 1) != 1 else {}),
            **({"objective": t["objective"]} if t.get("objective", "cost") != "cost" else {}),
        })

    def push_test_files(self, kind: str) -> list[str]:
        pt = self.exo["push_test"]
        return self.shard_files(kind, [pt["without"], pt["with"]])

    def push_test_conditions(self) -> list[str]:
        return [self.exo["push_test"]["without"], self.exo["push_test"]["with"]] if self.exo else []

    def posturography_pairs(self) -> list[list[str]]:
        """The conditions compared by seed in posturography: each injury against the reference,
        the device against none in the push test."""
        pairs = [[injured, self.reference] for injured in self.injured]
        if self.exo:
            pairs.append([self.exo["push_test"]["with"], self.exo["push_test"]["without"]])
        return pairs

    # --- push-recovery curves -----------------------------------------------------------
    def push_curve_levels(self) -> str:
        """Each curve condition's device, direction, level and impulse (JSON, for params)."""
        return _json(self.curve_levels)

    def push_curve_files(self, kind: str = "trials") -> list[str]:
        return self.shard_files(kind, [r["condition"] for r in self.curve_levels])

    # --- baselines and claims ------------------------------------------------------------
    def baseline_policy_input(self, wildcards) -> dict:
        learned = wildcards.controller in LEARNED
        return {"policy": f"results/baselines/{wildcards.controller}_policy.zip"} if learned else {}

    def training_input(self, wildcards) -> dict:
        return {"groups": "results/baselines/dynsyn_groups.json"} if wildcards.agent == "dynsyn" else {}

    def training_params(self, wildcards) -> str:
        """DynSyn's settings for its training (SAC's job does not depend on them)."""
        return self.dynsyn_params() if wildcards.agent == "dynsyn" else ""

    def dynsyn_params(self) -> str:
        return _json(self.baselines.get("dynsyn", {}))

    def training_curves(self) -> dict:
        return {a: f"results/baselines/{a}_training.csv" for a in LEARNED if a in self.baselines.get("controllers", [])}

    def baseline_files(self) -> list[str]:
        return [f"results/baselines/{c}.parquet" for c in self.baselines.get("controllers", [])]

    def claims_inputs(self, wildcards=None) -> dict:
        inputs = {**self.study_records(), "muscles": self.shard_files("muscles")}
        if self.baselines:
            inputs["baselines"] = self.baseline_files()
        if self.exo:
            inputs["glutei"] = "results/figures/push_glutei.csv"
        return inputs

    # --- renders --------------------------------------------------------------------------
    def _render_picks(self) -> dict:
        """Which trial each rendered picture shows (a query over the `trials` view, in
        workflow/sql/), its parameters, and the time shown (a column of the trial, or the end; where
        the picked trial has no such time, its last frame, with the pick's `without` written on it)."""
        conditions = self.parsed_conditions
        picks = {"fall": {"sql": "render_fall.sql", "params": {"ref": self.reference}, "at": "contact_time",
                          "without": "no fall of this study reached a contact event: its last frame"}}
        changed = [c for c, condition in conditions.items() if condition.muscle_force_scale]
        if changed:
            picks["injured"] = {"sql": "render_condition.sql", "params": {"c": changed[0]}, "muscles": True,
                                "at": None}
        assisted = [c for c, condition in conditions.items() if condition.exo]
        if assisted:
            picks["exo"] = {"sql": "render_condition.sql", "params": {"c": assisted[0]}, "at": None}
        for pick in picks.values():
            pick["sql"] = str(self.sql_dir / pick["sql"])
        return picks

    def render_outputs(self) -> dict:
        return {name: f"results/figures/render_{name}.png" for name in self.render_picks}

    def render_sql(self) -> list[str]:
        return sorted({p["sql"] for p in self.render_picks.values()})

    # --- cluster requests (hbc/study/job_resources.py); a retried job asks for more each attempt --
    def planner_config(self, condition: str | None = None) -> HbcConfig:
        return effective_config(self.profile.get("settings"), self.condition_settings(condition))

    def study_sim_seconds(self) -> float:
        """Every analysis rule reads the whole study's frames."""
        return sum(self.condition_duration(c) * len(s["seeds"]) for (c, _), s in self.shards.items())

    def condition_duration(self, condition: str) -> float:
        return condition_duration(self.config, condition)

    def shard_duration(self, wildcards) -> float:
        return self.condition_duration(wildcards.condition)

    def shard_sim_seconds(self, wildcards) -> float:
        return len(self.shard_seeds(wildcards)) * self.shard_duration(wildcards)

    def shard_runtime(self, wildcards, attempt) -> int:
        return attempt * resources.runtime_minutes(self.model_name, self.planner_config(wildcards.condition),
                                                   self.shard_sim_seconds(wildcards),
                                                   self.config.get("threads_per_trial", 1))

    def shard_mem_mb(self, wildcards, attempt) -> int:
        return attempt * resources.memory_mb(self.model_name, self.shard_sim_seconds(wildcards))

    def tuning_parallel(self) -> int:
        return min(self.exo["tuning"]["workers"], self.exo["tuning"]["trials"])

    def tuning_runtime(self, wildcards, attempt) -> int:
        t = self.exo["tuning"]
        sim = t["iterations"] * t["trials"] * t["duration"] / self.tuning_parallel()
        return attempt * resources.runtime_minutes(self.model_name, self.planner_config(), sim)

    def tuning_mem_mb(self, wildcards, attempt) -> int:
        held = self.exo["tuning"]["duration"] * self.tuning_parallel()
        return attempt * resources.memory_mb(self.model_name, held, processes=1 + self.tuning_parallel())

    def muscle_means_mem_mb(self, wildcards, attempt) -> int:
        return attempt * resources.muscle_means_memory_mb(self.model_name, self.shard_sim_seconds(wildcards))

    def analysis_mem_mb(self, wildcards, attempt) -> int:
        return attempt * resources.analysis_memory_mb(self.study_sim_seconds())

    def analysis_runtime(self, wildcards, attempt) -> int:
        return attempt * resources.analysis_runtime_minutes(self.study_sim_seconds())

    def render_mem_mb(self, wildcards, attempt) -> int:
        return attempt * resources.render_memory_mb(self.model_name, self.study_sim_seconds(), self.config["duration"])

    def sac_runtime(self, wildcards, attempt) -> int:
        return attempt * resources.sac_runtime_minutes(self.sac.timesteps)

    def dynsyn_groups_runtime(self, wildcards, attempt) -> int:
        return attempt * resources.dynsyn_groups_minutes(DynSynSettings.from_spec(self.baselines.get("dynsyn")).seconds)

    def sac_mem_mb(self, wildcards, attempt) -> int:
        return attempt * resources.sac_memory_mb(self.model_name)

    def baseline_runtime(self, wildcards, attempt) -> int:
        if wildcards.controller != "hbc":
            return attempt * resources.BASELINE_MINUTES
        sim = self.baselines["duration"] * self.baselines["trials"]
        return attempt * resources.runtime_minutes(self.model_name, self.planner_config(), sim)

    def baseline_mem_mb(self, wildcards, attempt) -> int:
        mb = resources.memory_mb(self.model_name, self.baselines["duration"])
        return attempt * (mb + (resources.TORCH_MEM_MB if wildcards.controller in LEARNED else 0))

