# Phase 5 rules (mechanisms): filled in by the mechanisms rules.
