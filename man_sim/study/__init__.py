"""Studies: one run end to end (:mod:`.pipeline`), its metrics (:mod:`.metrics`), the study-file
schema and grid (:mod:`.spec`), the joblib sweep runner (:mod:`.runner`) and what it writes —
tables (:mod:`.tables`), plots (:mod:`.plots`) and the report (:mod:`.report`). The command is
``python -m studies.sweep FILE.yaml``."""
