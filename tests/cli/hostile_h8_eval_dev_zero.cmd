model eval examples/models/wipe_left.json /dev/zero
