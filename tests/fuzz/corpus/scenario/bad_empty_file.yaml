# expect: -
# expect-text: empty
# Nothing but comments: no YAML document.
