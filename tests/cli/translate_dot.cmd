translate --dot "a U b"
