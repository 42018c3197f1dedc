serve --replay tests/cli/data/hostile/rec_label_unparsable.jsonl
