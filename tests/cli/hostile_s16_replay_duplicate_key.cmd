serve --replay tests/cli/data/hostile/rec_dup_t.jsonl
