# Phase 5 rules (ablation): filled in by the ablation rules.
