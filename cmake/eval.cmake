# binofeat-eval targets (issue 4); filled in by the evaluation work.
