"""nbgrader's configuration for the course's homework (run nbgrader from this folder).

    nbgrader generate_assignment homework     # source/homework -> release/homework (solutions cut out)
    nbgrader autograde homework               # submitted/STUDENT/homework -> autograded/, gradebook.db
    nbgrader export                           # gradebook.db -> grades.csv

The points per part are dqlesson.homework.part1.PARTS (tests/test_nbgrader.py checks they agree).
"""
c = get_config()  # noqa: F821 - nbgrader's config loader provides it

c.CourseDirectory.course_id = "dqlesson"
c.CourseDirectory.root = "."
# Each cell may take this long under autograde (the checks bound their own calls).
c.ExecutePreprocessor.timeout = 120
# What a student sees where a solution was cut out.
c.ClearSolutions.code_stub = {"python": "# YOUR CODE HERE\nraise NotImplementedError()"}
