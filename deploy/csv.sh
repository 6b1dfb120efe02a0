# Reading CSV columns by their header name (sourced by the scripts; progress.csv gains columns
# over versions, so a column number is not stable). csv_column FILE NAME prints the column's
# values, one per row; a missing column is an error naming it.
csv_column() {
  awk -F, -v c="$2" -v f="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == c) k = i
      if (!k) { print f ": no column " c > "/dev/stderr"; exit 2 }; next }
    { print $k }' "$1"
}
# csv_last FILE NAME: the column's value in the last row.
csv_last() { csv_column "$1" "$2" | tail -n 1; }
