# pre-commit (https://pre-commit.com) hooks: the same checks as CI, run on the files a commit
# touches. Install with `pre-commit install`; the hooks are local, so nothing is downloaded.
repos:
  - repo: local
    hooks:
      - id: clang-format
        name: clang-format (the repo's .clang-format)
        entry: clang-format --dry-run -Werror
        language: system
        files: \.(cpp|h)$
      - id: clang-tidy
        name: clang-tidy (the repo's .clang-tidy, build/compile_commands.json)
        entry: tools/tidy.sh build
        language: system
        files: ^(lib|apps)/.*\.cpp$
        stages: [manual]
      - id: pytest-report
        name: the report package's tests
        entry: tests/python/run-pytest.sh -m "not app"
        language: system
        files: ^(tools/ocslam_report|tests/python)/
        pass_filenames: false
