# Tig. 3: n6
!sthhhHT,e ess:!stThe he phestThe he phe p0 The pap.