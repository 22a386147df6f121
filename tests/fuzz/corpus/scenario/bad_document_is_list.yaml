# expect: -
# expect-text: expected a map of scenario keys
# The document must be a map.
- scenario: bad
