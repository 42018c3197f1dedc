translate --stat "G a"
