formula: G a
,
