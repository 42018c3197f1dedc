translate --stats=%q a
