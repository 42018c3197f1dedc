translate -f "G a" -f "F b"
