demos modules/learn/test/data/recordings.yaml scoop -o /tmp/rtlplan_cli_demos -n 2 --format npy
