# Test registry: sg_test(<label> <file in tests/<label>/> <layers it links>)
